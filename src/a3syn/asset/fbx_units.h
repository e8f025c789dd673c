#pragma once
// The FBX unit and axis settings (GlobalSettings) applied to an asset that assimp read, so an
// FBX reads at its true size in glTF's metres, +Y up (assimp reports them as metadata and
// leaves the coordinates as stored unless aiProcess_GlobalScale runs).
#include <assimp/scene.h>

#include "a3syn/asset/asset.h"

namespace a3syn {

//! Brings an FBX that assimp read to metres, +Y up, +Z front on its root: coordinates are in
//! UnitScaleFactor centimetres (FBX's meaning, which Blender, the FBX SDK and assimp's own
//! aiProcess_GlobalScale follow; Blender's exporter writes 1 with its objects scaled by 100).
//! Files written by assimp's exporter keep their coordinates as stored: it writes
//! UnitScaleFactor 1 whatever the units of the scene it was given (a glTF's metres) are.
void apply_fbx_units(const aiScene& scene, RiggedAsset& asset);

}  // namespace a3syn
