#pragma once
// Forward kinematics and its vector-Jacobian product: the one implementation behind
// skin_asset, the reference evaluators and the fit chain (optim/articulation.h).
//
// A node's local matrix with articulation is
//   local(a, d) = [M exp([a]) S | t + d]
// where [M | t] is the fixed part (M = R of TRS, or the linear part of a raw matrix), S the
// scale (identity for raw matrices), a the axis-angle rotation and d a translation offset in
// the parent's frame. world(i) = world(parent) * local(i); matrices are 3x4 affine.
#include <span>
#include <vector>

#include "a3syn/asset/node_order.h"
#include "a3syn/rig/pose.h"

namespace a3syn {

using Mat34 = Eigen::Matrix<double, 3, 4>;

//! The fixed part of every node's local transform for one rig state.
struct KinematicTree {
  std::vector<int> order;   //!< parents before children
  std::vector<int> parent;  //!< #nodes, -1 for roots
  std::vector<Mat34> left;  //!< #nodes [M | t]
  std::vector<Mat3> right;  //!< #nodes S
  std::size_t node_count() const { return parent.size(); }
};

//! InvalidInput when the state's node count differs from the asset's.
KinematicTree kinematic_tree(const RiggedAsset& asset, const RigState& state);

//! Which unknowns act on which node: rotation_index[i] (-1 = none) indexes rotations,
//! translation_index[i] (-1 = none) indexes translations. An empty index list means none.
struct NodeArticulation {
  std::span<const int> rotation_index;
  std::span<const Vec3> rotations;
  std::span<const int> translation_index;
  std::span<const Vec3> translations;  //!< offsets d, in the parent's frame and units
};

//! Per-node rotations and translations (#nodes each, or empty for none) as a NodeArticulation
//! over every node; its index lists point into identity, which must outlive it.
//! InvalidInput when a non-empty list does not have one entry per node.
NodeArticulation node_order_articulation(std::size_t nodes, const std::vector<Vec3>& rotations,
                                         const std::vector<Vec3>& translations,
                                         std::vector<int>& identity);

//! local and world (#nodes) for the articulation.
void forward_kinematics(const KinematicTree& tree, const NodeArticulation& art,
                        std::vector<Mat34>& local, std::vector<Mat34>& world);

//! Adjoint of forward_kinematics. world_bar (#nodes, dL/dworld) is consumed: on return it
//! holds the accumulated adjoints. Adds dL/da into rotation_bar (3 per rotation) and dL/dd
//! into translation_bar (3 per translation).
void forward_kinematics_vjp(const KinematicTree& tree, const NodeArticulation& art,
                            const std::vector<Mat34>& local, const std::vector<Mat34>& world,
                            std::vector<Mat34>& world_bar, std::span<double> rotation_bar,
                            std::span<double> translation_bar);

//! World matrices of every node (#nodes), before the pose's global similarity.
//! \param order from topological_order(asset)
//! \param rotations #nodes axis-angle articulations, or empty for none
//! \param translations #nodes offsets in the parent's frame (Pose::translations), or empty
std::vector<Mat4> forward_kinematics(const RiggedAsset& asset, const std::vector<int>& order,
                                     const RigState& state, const std::vector<Vec3>& rotations,
                                     const std::vector<Vec3>& translations = {});

//! c = a * b for 3x4 affine matrices (implicit last row 0 0 0 1).
inline Mat34 affine_mul(const Mat34& a, const Mat34& b) {
  Mat34 r;
  r.leftCols<3>().noalias() = a.leftCols<3>() * b.leftCols<3>();
  r.col(3).noalias() = a.leftCols<3>() * b.col(3);
  r.col(3) += a.col(3);
  return r;
}

//! Adjoint through c = a * b (affine): abar += cbar * [b; 0 0 0 1]^T.
inline void affine_mul_vjp_left(const Mat34& cbar, const Mat34& b, Mat34& abar) {
  abar.leftCols<3>().noalias() += cbar.leftCols<3>() * b.leftCols<3>().transpose();
  abar.leftCols<3>().noalias() += cbar.col(3) * b.col(3).transpose();
  abar.col(3) += cbar.col(3);
}

}  // namespace a3syn
