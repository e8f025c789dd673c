#include "a3syn/optim/articulation.h"

#include <algorithm>
#include <cmath>
#include <map>

#include "a3syn/core/errors.h"
#include "a3syn/rig/forward_kinematics.h"
#include "a3syn/rig/posed_asset.h"
#include "a3syn/rig/rotation_gradient.h"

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

Articulation::Articulation(const RiggedAsset& asset, const RigState& state,
                           const DegreesOfFreedom& dof)
    : Articulation(asset, state) {
  setup_translations(asset, state, dof);
}

void Articulation::setup_translations(const RiggedAsset& asset, const RigState& state,
                                      const DegreesOfFreedom& dof) {
  const std::size_t n = node_count();
  node_translation_.assign(n, -1);
  for (int node : dof.translated_nodes())
    if (node >= 0 && node < static_cast<int>(n) && node_bone_[node] >= 0)
      translated_bone_.push_back(node_bone_[node]);
  std::sort(translated_bone_.begin(), translated_bone_.end());
  translated_bone_.erase(std::unique(translated_bone_.begin(), translated_bone_.end()),
                         translated_bone_.end());
  if (translated_bone_.empty()) return;
  body_length_ = rest_body_length(asset, skinning_, state);
  // Zero articulation: the parents' scales turn body lengths into local units.
  std::vector<Mat34> local, world;
  forward_kinematics(tree_, NodeArticulation{}, local, world);
  for (std::size_t m = 0; m < translated_bone_.size(); ++m) {
    const int node = bone_node_[translated_bone_[m]];
    node_translation_[node] = static_cast<int>(m);
    const int par = tree_.parent[node];
    const double s = par >= 0 ? std::cbrt(std::abs(world[par].leftCols<3>().determinant())) : 1.0;
    translation_unit_.push_back(s > 0.0 ? body_length_ / s : body_length_);
  }
  // Per node: the nearest translated node at or above it, and its top bone (its skeleton
  // root). Two bones of different skeletons moved by different translations can come apart.
  std::vector<int> moved_by(n, -1), top_bone(n, -1);
  for (int i : tree_.order) {
    const int par = tree_.parent[i];
    moved_by[i] = node_translation_[i] >= 0 ? i : (par >= 0 ? moved_by[par] : -1);
    top_bone[i] = par >= 0 && top_bone[par] >= 0 ? top_bone[par] : (node_bone_[i] >= 0 ? i : -1);
  }
  // One seam per shared vertex and bone pair: the blend drags the vertex from where either
  // bone alone would put it by min(w_a, w_b) times the difference of the two; that drag
  // should stay what it was at zero articulation.
  const auto& sn = skinning_.slot_node;
  const auto& ib = skinning_.slot_inverse_bind;
  for (std::size_t v = 0; v < vertex_count(); ++v)
    for (int k1 = influences_.begin[v]; k1 < influences_.begin[v + 1]; ++k1)
      for (int k2 = k1 + 1; k2 < influences_.begin[v + 1]; ++k2) {
        const int s1 = influences_.slot[k1], s2 = influences_.slot[k2];
        const int a = sn[s1], b = sn[s2];
        if (top_bone[a] == top_bone[b] || moved_by[a] == moved_by[b]) continue;
        const double beta = std::min(influences_.q[k1][3], influences_.q[k2][3]);
        const Vec3& p = influences_.positions[v];
        const Vec4 p4(p.x(), p.y(), p.z(), 1.0);
        Seam seam;
        seam.node_a = a;
        seam.node_b = b;
        seam.e_a = beta * (ib[s1] * p4);
        seam.e_b = beta * (ib[s2] * p4);
        seam.rest_offset = world[a] * seam.e_a - world[b] * seam.e_b;
        seams_.push_back(seam);
      }
  for (Seam& seam : seams_) seam.weight = 1.0 / static_cast<double>(seams_.size());
}

FitParameters unpack(const VecX& x, const Articulation& m) {
  return unpack(x, m.bone_count(), m.translated_count());
}

FitParameters rest_parameters(const Articulation& m, const Similarity& T) {
  return rest_parameters(m.bone_count(), T, m.translated_count());
}

std::vector<ParameterGroup> parameter_groups(const Articulation& m, const LearningRates& rates) {
  return parameter_groups(m.bone_count(), rates, m.translated_count());
}

namespace {

NodeArticulation node_articulation(const Articulation& m, const FitParameters& p,
                                   const ChainState& st) {
  NodeArticulation art;
  art.rotation_index = m.node_bone();
  art.rotations = p.A;
  if (m.translated_count() > 0) {
    art.translation_index = m.node_translation();
    art.translations = st.offset;
  }
  return art;
}

}  // namespace

void chain_forward_matrices(const Articulation& m, const FitParameters& p, ChainState& st) {
  if (static_cast<int>(p.A.size()) != m.bone_count())
    throw InvalidInput("parameters have " + std::to_string(p.A.size()) +
                       " bone rotations, the rig has " + std::to_string(m.bone_count()) + " bones");
  const int M = m.translated_count();
  if (static_cast<int>(p.D.size()) != M)
    throw InvalidInput("parameters have " + std::to_string(p.D.size()) +
                       " bone translations, the articulation has " + std::to_string(M));
  st.offset.resize(M);
  for (int k = 0; k < M; ++k) st.offset[k] = m.translation_unit()[k] * p.D[k];
  forward_kinematics(m.tree(), node_articulation(m, p, st), st.local, st.world);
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
               std::vector<Mat34>& wg_bar, VecX& grad, const std::vector<Mat34>* world_bar) {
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
  if (world_bar)
    for (std::size_t i = 0; i < n; ++i) wg_bar[i] += (*world_bar)[i];
  const int M = m.translated_count();
  // The offsets are unit * D: their adjoint is gathered in local units, then scaled.
  std::vector<double> dbar(3 * M, 0.0);
  forward_kinematics_vjp(m.tree(), node_articulation(m, p, st), st.local, st.world, wg_bar,
                         std::span<double>(grad.data(), 3 * B), dbar);
  for (int k = 0; k < 3 * M; ++k) grad[3 * B + 7 + k] += m.translation_unit()[k / 3] * dbar[k];
  // Similarity: G = [e^s R(r) | t].
  grad.segment<3>(3 * B) += Gbar.col(3);
  const Mat3 Glbar = Gbar.leftCols<3>();
  grad.segment<3>(3 * B + 3) += rotation_vjp(p.T.rotation, st.global_scale * Glbar);
  grad[3 * B + 6] += Glbar.cwiseProduct(Gl).sum();
}

void slot_vjp(const Articulation& m, const FitParameters& p, const ChainState& st,
              const std::vector<Mat34>& slot_bar, VecX& grad, const std::vector<Mat34>* world_bar) {
  std::vector<Mat34> wg_bar(m.node_count(), Mat34::Zero());
  slot_matrices_vjp(m.skinning(), slot_bar, wg_bar);
  world_vjp(m, p, st, wg_bar, grad, world_bar);
}

std::vector<Vec3> bone_positions(const Articulation& m, const ChainState& st) {
  std::vector<Vec3> out(m.bone_count());
  for (int b = 0; b < m.bone_count(); ++b)
    out[b] = st.global.leftCols<3>() * st.world[m.bone_node()[b]].col(3) + st.global.col(3);
  return out;
}

}  // namespace a3syn
