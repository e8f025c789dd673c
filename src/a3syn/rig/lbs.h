#pragma once
// Linear blend skinning of every mesh instance of an asset into world space (DESIGN.md 8):
// a skinned vertex is sum_k w_k * (world(joint_k) * inverseBind_k) * v, the transform of the
// node carrying the mesh ignored; a mesh without a skin rides its node, v -> world(node) * v.
// Both cases are one scheme here: every influence names a "slot" = (node, inverse bind).
#include <vector>

#include "a3syn/rig/pose.h"

namespace a3syn {

struct SkinningData {
  //! One node that carries a mesh; its vertices are its primitives' concatenated in order.
  struct Instance {
    int node = -1;
    int mesh = -1;
    int skin = -1;  //!< -1 = rides its node
    std::size_t first_vertex = 0;
    std::size_t vertex_count = 0;
    //! Morph target deltas, each vertex_count long (empty when the mesh has none).
    std::vector<std::vector<Vec3>> morph_deltas;
  };
  std::vector<Instance> instances;
  std::vector<int> slot_node;          //!< #S node whose world matrix drives the slot
  std::vector<Mat4> slot_inverse_bind; //!< #S
  int influences = 0;                  //!< K per vertex (padded with zero weights)
  std::vector<int> slot;               //!< #V by K; valid slots first, -1 pads the row
  std::vector<double> weight;          //!< #V by K, rows normalised to sum 1
  std::vector<Vec3> bind_positions;    //!< #V mesh-space positions without morphs
  std::vector<int> triangle_offset;    //!< per instance, first triangle in `triangles`
  std::vector<Vec3i> triangles;        //!< all instances' triangles, global vertex indices
  std::vector<int> triangle_material;  //!< per triangle material or -1
  std::vector<Vec2> uvs;               //!< #V base-colour texcoords (zero where none)

  std::size_t vertex_count() const { return bind_positions.size(); }
};

//! Builds the skinning tables. Rows whose weights sum to zero stay at their bind position
//! (rig checks report them). InvalidInput when a joint index points outside its skin.
SkinningData prepare_skinning(const RiggedAsset& asset);

//! Bind positions with the state's morph weights applied (node override, else the mesh's
//! defaults), #V.
std::vector<Vec3> morphed_positions(const RiggedAsset& asset, const SkinningData& data,
                                    const RigState& state);

//! Per-slot skinning matrices world(node) * inverse bind, #S.
std::vector<Mat4> slot_matrices(const SkinningData& data, const std::vector<Mat4>& world);

//! LBS of positions (#V, usually morphed_positions) with per-slot matrices; out is #V.
void lbs(const SkinningData& data, const std::vector<Mat4>& slots,
         const std::vector<Vec3>& positions, std::vector<Vec3>& out);

//! The whole chain: state + pose -> world vertices (#V, global similarity applied).
std::vector<Vec3> skin_asset(const RiggedAsset& asset, const SkinningData& data,
                             const std::vector<int>& order, const RigState& state,
                             const Pose& pose);

}  // namespace a3syn
