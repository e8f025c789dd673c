#pragma once
// glTF 2.0 writer: the asset with a pose applied as node rotations (the rig stays editable
// in Blender) and, optionally, the skinned mesh baked as an extra unskinned mesh node.
#include <filesystem>
#include <vector>

#include "a3syn/asset/asset.h"

namespace a3syn {

struct GltfWriteOptions {
  //! Per node axis-angle rotations applied after each node's rest rotation (empty = rest).
  std::vector<Vec3> rotations;
  //! Global similarity written as a new root node above the asset's roots (identity = none).
  Mat4 global = Mat4::Identity();
  //! Also write the posed, skinned vertices as a static mesh (#V of prepare_skinning order).
  std::vector<Vec3> baked_vertices;
  bool write_animations = true;
  std::string generator = "a3syn";
};

//! Writes .glb (binary) or .gltf (JSON with the buffer embedded as a data URI) by extension.
//! Written atomically; weights are renormalised on write.
void write_gltf(const RiggedAsset& asset, const std::filesystem::path& path,
                const GltfWriteOptions& options = {});

}  // namespace a3syn
