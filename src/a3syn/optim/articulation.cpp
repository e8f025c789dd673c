#include "a3syn/optim/articulation.h"

#include "a3syn/core/errors.h"
#include "a3syn/optim/rotation_gradient.h"
#include "a3syn/rig/forward_kinematics.h"
#include "a3syn/rig/posed_asset.h"

namespace a3syn {

namespace {

// a (3x4 affine) * b (3x4 affine), both with an implicit last row 0 0 0 1.
inline Mat34 affine_mul(const Mat34& a, const Mat34& b) {
  Mat34 r;
  r.leftCols<3>().noalias() = a.leftCols<3>() * b.leftCols<3>();
  r.col(3).noalias() = a.leftCols<3>() * b.col(3);
  r.col(3) += a.col(3);
  return r;
}

// Adjoint through c = a * b (affine): given cbar, abar += cbar * [b; 0 0 0 1]^T.
inline void affine_mul_vjp_left(const Mat34& cbar, const Mat34& b, Mat34& abar) {
  abar.leftCols<3>().noalias() += cbar.leftCols<3>() * b.leftCols<3>().transpose();
  abar.leftCols<3>().noalias() += cbar.col(3) * b.col(3).transpose();
  abar.col(3) += cbar.col(3);
}

}  // namespace

Articulation::Articulation(const RiggedAsset& asset, const RigState& state)
    : skinning_(prepare_skinning(asset)),
      positions_(morphed_positions(asset, skinning_, state)),
      order_(topological_order(asset)) {
  const std::size_t n = asset.nodes.size();
  if (state.locals.size() != n)
    throw InvalidInput("rig state has " + std::to_string(state.locals.size()) +
                       " node transforms, asset has " + std::to_string(n) + " nodes");
  parent_.resize(n);
  left_.resize(n);
  right_.resize(n);
  for (std::size_t i = 0; i < n; ++i) {
    parent_[i] = asset.nodes[i].parent;
    const LocalTransform& l = state.locals[i];
    if (l.use_matrix) {
      left_[i] = l.matrix.topRows<3>();
      right_[i].setIdentity();
    } else {
      left_[i].leftCols<3>() = l.rotation.normalized().toRotationMatrix();
      left_[i].col(3) = l.translation;
      right_[i] = l.scale.asDiagonal();
    }
  }
  bone_node_ = skin_joint_nodes(asset);
  node_bone_.assign(n, -1);
  for (std::size_t b = 0; b < bone_node_.size(); ++b)
    node_bone_[bone_node_[b]] = static_cast<int>(b);
  bone_level_.resize(bone_node_.size());
  bone_name_.resize(bone_node_.size());
  for (std::size_t b = 0; b < bone_node_.size(); ++b) {
    int level = 0;
    for (int p = parent_[bone_node_[b]]; p >= 0; p = parent_[p])
      if (node_bone_[p] >= 0) ++level;
    bone_level_[b] = level;
    bone_name_[b] = asset.nodes[bone_node_[b]].name;
  }
  // Compact influences (zero weights dropped) with q = w [p; 1].
  const std::size_t nv = skinning_.vertex_count();
  const int K = skinning_.influences;
  influence_begin_.assign(nv + 1, 0);
  vertex_bone_.assign(nv, -1);
  for (std::size_t v = 0; v < nv; ++v) {
    double best = 0.0;
    for (int k = 0; k < K; ++k) {
      const int s = skinning_.slot[v * K + k];
      const double w = skinning_.weight[v * K + k];
      if (s < 0 || !(w > 0.0)) continue;
      influence_slot_.push_back(s);
      influence_q_.push_back(w *
                             Vec4(positions_[v].x(), positions_[v].y(), positions_[v].z(), 1.0));
      if (w > best) {
        best = w;
        vertex_bone_[v] = node_bone_[skinning_.slot_node[s]];
      }
    }
    influence_begin_[v + 1] = static_cast<int>(influence_slot_.size());
  }
}

void chain_forward_matrices(const Articulation& m, const FitParameters& p, ChainState& st) {
  const std::size_t n = m.node_count();
  if (static_cast<int>(p.A.size()) != m.bone_count())
    throw InvalidInput("parameters have " + std::to_string(p.A.size()) +
                       " bone rotations, the rig has " + std::to_string(m.bone_count()) + " bones");
  st.local.resize(n);
  st.world.resize(n);
  const auto& nb = m.node_bone();
  for (int i : m.order()) {
    const Mat34& left = m.local_fixed_left()[i];
    Mat34& L = st.local[i];
    const int b = nb[i];
    if (b >= 0 && p.A[b].squaredNorm() > 0.0)
      L.leftCols<3>().noalias() =
          left.leftCols<3>() * rotation_from_axis_angle(p.A[b]) * m.local_fixed_right()[i];
    else
      L.leftCols<3>().noalias() = left.leftCols<3>() * m.local_fixed_right()[i];
    L.col(3) = left.col(3);
    const int par = m.parent()[i];
    st.world[i] = par >= 0 ? affine_mul(st.world[par], L) : L;
  }
  st.global_rotation = rotation_from_axis_angle(p.T.rotation);
  st.global_scale = std::exp(p.T.log_scale);
  Mat34& G = st.global;
  G.leftCols<3>() = st.global_scale * st.global_rotation;
  G.col(3) = p.T.translation;
  const auto& sn = m.slot_node();
  const auto& ib = m.slot_inverse_bind();
  st.slot.resize(sn.size());
  for (std::size_t s = 0; s < sn.size(); ++s)
    st.slot[s].noalias() = affine_mul(G, st.world[sn[s]]) * ib[s];
}

void chain_forward_vertices(const Articulation& m, ChainState& st) {
  const std::size_t nv = m.vertex_count();
  st.y.resize(nv);
  const int* begin = m.influence_begin().data();
  const int* slot = m.influence_slot().data();
  const double* q = m.influence_q().data()->data();
  const Mat34* S = st.slot.data();
  const Vec3* rest = m.positions().data();
  Vec3* y = st.y.data();
  for (std::size_t v = 0; v < nv; ++v) {
    const int b = begin[v], e = begin[v + 1];
    if (b == e) {
      y[v] = rest[v];
      continue;
    }
    // Plain scalar sums over the column-major 3x4 slot matrices: the compiler keeps the three
    // accumulators in registers across the influences.
    double y0 = 0, y1 = 0, y2 = 0;
    for (int k = b; k < e; ++k) {
      const double* M = S[slot[k]].data();
      const double* qk = q + 4 * k;
      y0 += M[0] * qk[0] + M[3] * qk[1] + M[6] * qk[2] + M[9] * qk[3];
      y1 += M[1] * qk[0] + M[4] * qk[1] + M[7] * qk[2] + M[10] * qk[3];
      y2 += M[2] * qk[0] + M[5] * qk[1] + M[8] * qk[2] + M[11] * qk[3];
    }
    y[v] = Vec3(y0, y1, y2);
  }
}

void lbs_vjp_vertex(const Articulation& m, int v, const Vec3& ybar, std::vector<Mat34>& slot_bar) {
  const int b = m.influence_begin()[v], e = m.influence_begin()[v + 1];
  const int* slot = m.influence_slot().data();
  const Vec4* q = m.influence_q().data();
  for (int k = b; k < e; ++k) slot_bar[slot[k]].noalias() += ybar * q[k].transpose();
}

void lbs_vjp(const Articulation& m, std::span<const int> vertices, std::span<const Vec3> ybar,
             std::vector<Mat34>& slot_bar) {
  for (std::size_t i = 0; i < vertices.size(); ++i)
    lbs_vjp_vertex(m, vertices[i], ybar[i], slot_bar);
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
  // FK, children before parents: W_i = W_p L_i.
  const auto& order = m.order();
  const auto& nb = m.node_bone();
  for (auto it = order.rbegin(); it != order.rend(); ++it) {
    const int i = *it;
    const Mat34& Wbar = wg_bar[i];
    const int par = m.parent()[i];
    const int b = nb[i];
    if (b >= 0) {
      // L_lin = M E(a) S: dE = M^T Lbar_lin S^T, Lbar_lin = Wp_lin^T Wbar_lin.
      Mat3 Lbar = par >= 0 ? Mat3(st.world[par].leftCols<3>().transpose() * Wbar.leftCols<3>())
                           : Mat3(Wbar.leftCols<3>());
      const Mat3 Ebar = m.local_fixed_left()[i].leftCols<3>().transpose() * Lbar *
                        m.local_fixed_right()[i].transpose();
      grad.segment<3>(3 * b) += rotation_vjp(p.A[b], Ebar);
    }
    if (par >= 0) affine_mul_vjp_left(Wbar, st.local[i], wg_bar[par]);
  }
  // Similarity: G = [e^s R(r) | t].
  grad.segment<3>(3 * B) += Gbar.col(3);
  const Mat3 Glbar = Gbar.leftCols<3>();
  grad.segment<3>(3 * B + 3) += rotation_vjp(p.T.rotation, st.global_scale * Glbar);
  grad[3 * B + 6] += Glbar.cwiseProduct(Gl).sum();
}

void slot_vjp(const Articulation& m, const FitParameters& p, const ChainState& st,
              const std::vector<Mat34>& slot_bar, VecX& grad) {
  std::vector<Mat34> wg_bar(m.node_count(), Mat34::Zero());
  const auto& sn = m.slot_node();
  const auto& ib = m.slot_inverse_bind();
  // S_s = Wg_n * IB_s with Wg's top three rows (IB a full 4x4): Wg_bar_n += S_bar_s * IB_s^T.
  for (std::size_t s = 0; s < sn.size(); ++s)
    wg_bar[sn[s]].noalias() += slot_bar[s] * ib[s].transpose();
  world_vjp(m, p, st, wg_bar, grad);
}

std::vector<Vec3> bone_positions(const Articulation& m, const ChainState& st) {
  std::vector<Vec3> out(m.bone_count());
  for (int b = 0; b < m.bone_count(); ++b)
    out[b] = st.global.leftCols<3>() * st.world[m.bone_node()[b]].col(3) + st.global.col(3);
  return out;
}

}  // namespace a3syn
