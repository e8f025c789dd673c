#pragma once
// What a pose is (DESIGN.md section 1): per node an axis-angle rotation applied in the node's
// local frame after its rest rotation and, for bones that have the degree of freedom
// (rig/degrees_of_freedom.h), a translation offset d in the parent's frame,
// local = (T + d) * R * exp([a]) * S, plus a global similarity
// placement = translation + R(rotation) * exp(log_scale) * x. a = 0, d = 0 is the node's own TRS.
#include <vector>

#include "a3syn/asset/asset.h"

namespace a3syn {

//! Global placement of the whole object: x -> t + R(r) * exp(log_scale) * x.
struct Similarity {
  Vec3 translation = Vec3::Zero();
  Vec3 rotation = Vec3::Zero();  //!< axis-angle
  double log_scale = 0.0;

  double scale() const;
  Mat4 matrix() const;
  Vec3 apply(const Vec3& x) const;
  std::vector<Vec3> apply(const std::vector<Vec3>& points) const;
  //! The benchmark cases' placement: translation + R_y(yaw) * scale * x.
  static Similarity from_yaw(double scale, double yaw_deg, const Vec3& translation);
};

//! A node's local transform as TRS (or a raw matrix for sheared nodes).
struct LocalTransform {
  Vec3 translation = Vec3::Zero();
  Quat rotation = Quat::Identity();
  Vec3 scale = Vec3::Ones();
  bool use_matrix = false;
  Mat4 matrix = Mat4::Identity();
};

//! The state a clip (or the rest pose) puts the rig in before articulation: local transforms
//! per node and morph weights per node (empty vector = the mesh's default weights).
struct RigState {
  std::vector<LocalTransform> locals;              //!< #nodes
  std::vector<std::vector<double>> morph_weights;  //!< #nodes
};

//! Articulation on top of a RigState.
struct Pose {
  std::vector<Vec3> rotations;  //!< #nodes axis-angle vectors (empty = all zero)
  //! #nodes translation offsets added to the local translation, in the parent's frame and
  //! units (empty = all zero)
  std::vector<Vec3> translations;
  Similarity global;
};

//! The asset's own rest state: every node's TRS, default morph weights.
RigState rest_state(const RiggedAsset& asset);

//! Local matrix (T + d) * R * exp([a]) * S of one node (a in the node's local frame after R,
//! d in the parent's frame).
Mat4 local_matrix(const LocalTransform& local, const Vec3& a, const Vec3& d = Vec3::Zero());

}  // namespace a3syn
