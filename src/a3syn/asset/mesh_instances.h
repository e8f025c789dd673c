#pragma once
// The asset's global vertex order: every node that carries a mesh, in node order, with its
// primitives' vertices concatenated. Skinning tables, baked vertices and reference files all
// index vertices this way.
#include <cstddef>
#include <vector>

#include "a3syn/asset/asset.h"

namespace a3syn {

struct MeshInstance {
  int node = -1;
  int mesh = -1;
  std::size_t first_vertex = 0;
  std::size_t vertex_count = 0;
};

//! InvalidInput when a node names a mesh that does not exist.
std::vector<MeshInstance> mesh_instances(const RiggedAsset& asset);

}  // namespace a3syn
