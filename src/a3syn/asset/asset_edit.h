#pragma once
// Building assets out of other assets: a static scene mesh as an asset (so it can be written
// as glTF), several assets merged into one file, a clip pose frozen into the rest TRS.
#include <string>

#include "a3syn/asset/asset.h"
#include "a3syn/asset/triangle_mesh.h"

namespace a3syn {

//! One node carrying one mesh with a primitive per material.
RiggedAsset asset_from_triangle_mesh(const TriangleMesh& mesh, const std::string& name);

//! Appends b's nodes, meshes, skins, materials, textures and clips to a (indices re-based,
//! b's roots become roots of a); copyright, generator, scene name and extras that a lacks
//! are b's.
void merge_assets(RiggedAsset& a, const RiggedAsset& b);

//! Wraps the asset's roots under a new root node with the given local transform.
void add_root_transform(RiggedAsset& asset, const Mat4& transform, const std::string& name);

}  // namespace a3syn
