#include "a3syn/rig/forward_kinematics.h"

#include <string>

#include "a3syn/core/errors.h"
#include "a3syn/rig/rotation_gradient.h"

namespace a3syn {

KinematicTree kinematic_tree(const RiggedAsset& asset, const RigState& state) {
  const std::size_t n = asset.nodes.size();
  if (state.locals.size() != n)
    throw InvalidInput("rig state has " + std::to_string(state.locals.size()) +
                       " local transforms for " + std::to_string(n) + " nodes");
  KinematicTree k;
  k.order = topological_order(asset);
  k.parent.resize(n);
  k.left.resize(n);
  k.right.resize(n);
  for (std::size_t i = 0; i < n; ++i) {
    k.parent[i] = asset.nodes[i].parent;
    const LocalTransform& l = state.locals[i];
    if (l.use_matrix) {
      k.left[i] = l.matrix.topRows<3>();
      k.right[i].setIdentity();
    } else {
      k.left[i].leftCols<3>() = l.rotation.normalized().toRotationMatrix();
      k.left[i].col(3) = l.translation;
      k.right[i] = l.scale.asDiagonal();
    }
  }
  return k;
}

namespace {

inline int index_of(std::span<const int> index, int i) { return index.empty() ? -1 : index[i]; }

}  // namespace

void forward_kinematics(const KinematicTree& k, const NodeArticulation& art,
                        std::vector<Mat34>& local, std::vector<Mat34>& world) {
  const std::size_t n = k.node_count();
  local.resize(n);
  world.resize(n);
  for (int i : k.order) {
    const Mat34& left = k.left[i];
    Mat34& L = local[i];
    const int r = index_of(art.rotation_index, i);
    if (r >= 0 && art.rotations[r].squaredNorm() > 0.0)
      L.leftCols<3>().noalias() =
          left.leftCols<3>() * rotation_from_axis_angle(art.rotations[r]) * k.right[i];
    else
      L.leftCols<3>().noalias() = left.leftCols<3>() * k.right[i];
    L.col(3) = left.col(3);
    const int d = index_of(art.translation_index, i);
    if (d >= 0) L.col(3) += art.translations[d];
    const int par = k.parent[i];
    world[i] = par >= 0 ? affine_mul(world[par], L) : L;
  }
}

void forward_kinematics_vjp(const KinematicTree& k, const NodeArticulation& art,
                            const std::vector<Mat34>& local, const std::vector<Mat34>& world,
                            std::vector<Mat34>& world_bar, std::span<double> rotation_bar,
                            std::span<double> translation_bar) {
  // Children before parents: W_i = W_p L_i.
  for (auto it = k.order.rbegin(); it != k.order.rend(); ++it) {
    const int i = *it;
    const Mat34& Wbar = world_bar[i];
    const int par = k.parent[i];
    const int r = index_of(art.rotation_index, i);
    const int d = index_of(art.translation_index, i);
    if (r >= 0) {
      // L_lin = M E(a) S: dE = M^T Lbar_lin S^T, Lbar_lin = Wp_lin^T Wbar_lin.
      const Mat3 Lbar = par >= 0 ? Mat3(world[par].leftCols<3>().transpose() * Wbar.leftCols<3>())
                                 : Mat3(Wbar.leftCols<3>());
      const Mat3 Ebar = k.left[i].leftCols<3>().transpose() * Lbar * k.right[i].transpose();
      Eigen::Map<Vec3>(rotation_bar.data() + 3 * r) += rotation_vjp(art.rotations[r], Ebar);
    }
    if (d >= 0) {
      // L_t = t + d: dbar = Wp_lin^T Wbar_t.
      const Vec3 tbar =
          par >= 0 ? Vec3(world[par].leftCols<3>().transpose() * Wbar.col(3)) : Vec3(Wbar.col(3));
      Eigen::Map<Vec3>(translation_bar.data() + 3 * d) += tbar;
    }
    if (par >= 0) affine_mul_vjp_left(Wbar, local[i], world_bar[par]);
  }
}

NodeArticulation node_order_articulation(std::size_t nodes, const std::vector<Vec3>& rotations,
                                         const std::vector<Vec3>& translations,
                                         std::vector<int>& identity) {
  const auto check = [nodes](const std::vector<Vec3>& v, const char* what) {
    if (!v.empty() && v.size() != nodes)
      throw InvalidInput("pose has " + std::to_string(v.size()) + " " + what + " for " +
                         std::to_string(nodes) + " nodes");
  };
  check(rotations, "rotations");
  check(translations, "translations");
  identity.resize(rotations.empty() && translations.empty() ? 0 : nodes);
  for (std::size_t i = 0; i < identity.size(); ++i) identity[i] = static_cast<int>(i);
  NodeArticulation art;
  if (!rotations.empty()) {
    art.rotation_index = identity;
    art.rotations = rotations;
  }
  if (!translations.empty()) {
    art.translation_index = identity;
    art.translations = translations;
  }
  return art;
}

std::vector<Mat4> forward_kinematics(const RiggedAsset& asset, const std::vector<int>& order,
                                     const RigState& state, const std::vector<Vec3>& rotations,
                                     const std::vector<Vec3>& translations) {
  std::vector<int> identity;
  const NodeArticulation art =
      node_order_articulation(asset.nodes.size(), rotations, translations, identity);
  KinematicTree k = kinematic_tree(asset, state);
  k.order = order;
  std::vector<Mat34> local, world;
  forward_kinematics(k, art, local, world);
  std::vector<Mat4> out(world.size(), Mat4::Identity());
  for (std::size_t i = 0; i < world.size(); ++i) out[i].topRows<3>() = world[i];
  return out;
}

}  // namespace a3syn
