#include "a3syn/optim/articulation.h"

#include "a3syn/core/errors.h"
#include "a3syn/rig/rotation_gradient.h"
#include "a3syn/rig/forward_kinematics.h"
#include "a3syn/rig/posed_asset.h"

namespace a3syn {

Articulation::Articulation(const RiggedAsset& asset, const RigState& state)
    : skinning_(prepare_skinning(asset)),
      influences_(skin_influences(skinning_, morphed_positions(asset, skinning_, state))),
      tree_(kinematic_tree(asset, state)) {
  const std::size_t n = asset.nodes.size();
  bone_node_ = skin_joint_nodes(asset);
  node_bone_.assign(n, -1);
  for (std::size_t b = 0; b < bone_node_.size(); ++b)
    node_bone_[bone_node_[b]] = static_cast<int>(b);
  bone_level_.resize(bone_node_.size());
  bone_name_.resize(bone_node_.size());
  for (std::size_t b = 0; b < bone_node_.size(); ++b) {
    int level = 0;
    for (int p = tree_.parent[bone_node_[b]]; p >= 0; p = tree_.parent[p])
      if (node_bone_[p] >= 0) ++level;
    bone_level_[b] = level;
    bone_name_[b] = asset.nodes[bone_node_[b]].name;
  }
  // The bone of each vertex's largest weight (the first of equal ones).
  const std::size_t nv = influences_.vertex_count();
  vertex_bone_.assign(nv, -1);
  for (std::size_t v = 0; v < nv; ++v) {
    double best = 0.0;
    for (int k = influences_.begin[v]; k < influences_.begin[v + 1]; ++k) {
      const double w = influences_.q[k][3];
      if (w > best) {
        best = w;
        vertex_bone_[v] = node_bone_[skinning_.slot_node[influences_.slot[k]]];
      }
    }
  }
}

namespace {

NodeArticulation node_articulation(const Articulation& m, const FitParameters& p) {
  NodeArticulation art;
  art.rotation_index = m.node_bone();
  art.rotations = p.A;
  return art;
}

}  // namespace

void chain_forward_matrices(const Articulation& m, const FitParameters& p, ChainState& st) {
  if (static_cast<int>(p.A.size()) != m.bone_count())
    throw InvalidInput("parameters have " + std::to_string(p.A.size()) +
                       " bone rotations, the rig has " + std::to_string(m.bone_count()) + " bones");
  forward_kinematics(m.tree(), node_articulation(m, p), st.local, st.world);
  st.global_rotation = rotation_from_axis_angle(p.T.rotation);
  st.global_scale = std::exp(p.T.log_scale);
  Mat34& G = st.global;
  G.leftCols<3>() = st.global_scale * st.global_rotation;
  G.col(3) = p.T.translation;
  slot_matrices(m.skinning(), st.world, &G, st.slot);
}

void chain_forward_vertices(const Articulation& m, ChainState& st) {
  lbs(m.influences(), st.slot, st.y);
}

void lbs_vjp_vertex(const Articulation& m, int v, const Vec3& ybar, std::vector<Mat34>& slot_bar) {
  lbs_vertex_vjp(m.influences(), v, ybar, slot_bar.data());
}

void lbs_vjp(const Articulation& m, std::span<const int> vertices, std::span<const Vec3> ybar,
             std::vector<Mat34>& slot_bar) {
  for (std::size_t i = 0; i < vertices.size(); ++i)
    lbs_vertex_vjp(m.influences(), vertices[i], ybar[i], slot_bar.data());
}

void world_vjp(const Articulation& m, const FitParameters& p, const ChainState& st,
               std::vector<Mat34>& wg_bar, VecX& grad) {
  const int B = m.bone_count();
  // Wg_n = G * W_n: Gbar += Wg_bar_n [W_n; 0001]^T and W_bar_n = Gl^T Wg_bar_n.
  Mat34 Gbar = Mat34::Zero();
  const Mat3 Gl = st.global_scale * st.global_rotation;
  const std::size_t n = m.node_count();
  for (std::size_t i = 0; i < n; ++i) {
    if (wg_bar[i].isZero(0.0)) continue;
    affine_mul_vjp_left(wg_bar[i], st.world[i], Gbar);
    wg_bar[i] = (Gl.transpose() * wg_bar[i]).eval();
  }
  forward_kinematics_vjp(m.tree(), node_articulation(m, p), st.local, st.world, wg_bar,
                         std::span<double>(grad.data(), 3 * B), {});
  // Similarity: G = [e^s R(r) | t].
  grad.segment<3>(3 * B) += Gbar.col(3);
  const Mat3 Glbar = Gbar.leftCols<3>();
  grad.segment<3>(3 * B + 3) += rotation_vjp(p.T.rotation, st.global_scale * Glbar);
  grad[3 * B + 6] += Glbar.cwiseProduct(Gl).sum();
}

void slot_vjp(const Articulation& m, const FitParameters& p, const ChainState& st,
              const std::vector<Mat34>& slot_bar, VecX& grad) {
  std::vector<Mat34> wg_bar(m.node_count(), Mat34::Zero());
  slot_matrices_vjp(m.skinning(), slot_bar, wg_bar);
  world_vjp(m, p, st, wg_bar, grad);
}

std::vector<Vec3> bone_positions(const Articulation& m, const ChainState& st) {
  std::vector<Vec3> out(m.bone_count());
  for (int b = 0; b < m.bone_count(); ++b)
    out[b] = st.global.leftCols<3>() * st.world[m.bone_node()[b]].col(3) + st.global.col(3);
  return out;
}

}  // namespace a3syn
