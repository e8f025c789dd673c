#pragma once
// Linear blend skinning of every mesh instance of an asset into world space (DESIGN.md 8):
// a skinned vertex is sum_k w_k * (world(joint_k) * inverseBind_k) * v, the transform of the
// node carrying the mesh ignored; a mesh without a skin rides its node, v -> world(node) * v.
// Both cases are one scheme here: every influence names a "slot" = (node, inverse bind).
//
// One kernel does the blending for skin_asset and for the fit chain: with the per-influence
// constants q_vk = w_vk [p_v; 1], a posed vertex is y_v = sum_k S_{slot_vk} q_vk, S the 3x4
// slot matrices; its adjoint adds ybar q_vk^T to the slot adjoints.
#include <span>
#include <vector>

#include "a3syn/rig/forward_kinematics.h"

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
  std::vector<int> slot_node;           //!< #S node whose world matrix drives the slot
  std::vector<Mat4> slot_inverse_bind;  //!< #S
  int influences = 0;                   //!< K per vertex (padded with zero weights)
  std::vector<int> slot;                //!< #V by K; valid slots first, -1 pads the row
  std::vector<double> weight;           //!< #V by K, rows normalised to sum 1
  std::vector<Vec3> bind_positions;     //!< #V mesh-space positions without morphs
  std::vector<int> triangle_offset;     //!< per instance, first triangle in `triangles`
  std::vector<Vec3i> triangles;         //!< all instances' triangles, global vertex indices
  std::vector<int> triangle_material;   //!< per triangle material or -1
  std::vector<Vec2> uvs;                //!< #V base-colour texcoords (zero where none)

  std::size_t vertex_count() const { return bind_positions.size(); }
};

//! Builds the skinning tables. Rows whose weights sum to zero stay at their bind position
//! (rig checks report them). InvalidInput when a joint index points outside its skin.
SkinningData prepare_skinning(const RiggedAsset& asset);

//! Bind positions with the state's morph weights applied (node override, else the mesh's
//! defaults), #V.
std::vector<Vec3> morphed_positions(const RiggedAsset& asset, const SkinningData& data,
                                    const RigState& state);

//! Compact influences (zero weights dropped) in CSR form with q = w [p; 1].
struct SkinInfluences {
  std::vector<int> begin;       //!< #V + 1
  std::vector<int> slot;        //!< per influence
  std::vector<Vec4> q;          //!< per influence, w_vk [p_v; 1]
  std::vector<Vec3> positions;  //!< #V the positions p_v (kept for vertices without influence)
  std::size_t vertex_count() const { return positions.size(); }
};

//! \param positions #V, usually morphed_positions
SkinInfluences skin_influences(const SkinningData& data, const std::vector<Vec3>& positions);

//! Posed vertex v: sum_k S_{slot_vk} q_vk, its position p_v when it has no influence.
//! \param slots #S 3x4 slot matrices
inline Vec3 lbs_vertex(const SkinInfluences& in, const Mat34* slots, int v) {
  const int b = in.begin[v], e = in.begin[v + 1];
  if (b == e) return in.positions[v];
  const int* slot = in.slot.data();
  const double* q = in.q.data()->data();
  // Plain scalar sums over the column-major 3x4 slot matrices: the compiler keeps the three
  // accumulators in registers across the influences.
  double y0 = 0, y1 = 0, y2 = 0;
  for (int k = b; k < e; ++k) {
    const double* M = slots[slot[k]].data();
    const double* qk = q + 4 * k;
    y0 += M[0] * qk[0] + M[3] * qk[1] + M[6] * qk[2] + M[9] * qk[3];
    y1 += M[1] * qk[0] + M[4] * qk[1] + M[7] * qk[2] + M[10] * qk[3];
    y2 += M[2] * qk[0] + M[5] * qk[1] + M[8] * qk[2] + M[11] * qk[3];
  }
  return Vec3(y0, y1, y2);
}

//! Adjoint of lbs_vertex: slot_bar[s] += ybar q_vk^T for the vertex's influences.
inline void lbs_vertex_vjp(const SkinInfluences& in, int v, const Vec3& ybar, Mat34* slot_bar) {
  const int b = in.begin[v], e = in.begin[v + 1];
  for (int k = b; k < e; ++k) slot_bar[in.slot[k]].noalias() += ybar * in.q[k].transpose();
}

//! All #V posed vertices into out.
void lbs(const SkinInfluences& in, const std::vector<Mat34>& slots, std::vector<Vec3>& out);

//! Per-slot skinning matrices G * world(node) * inverse bind (#S), G = identity when null.
void slot_matrices(const SkinningData& data, const std::vector<Mat34>& world, const Mat34* G,
                   std::vector<Mat34>& slots);

//! Adjoint of slot_matrices without G: world_bar[node] += slot_bar[s] * inverse_bind^T.
void slot_matrices_vjp(const SkinningData& data, const std::vector<Mat34>& slot_bar,
                       std::vector<Mat34>& world_bar);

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
