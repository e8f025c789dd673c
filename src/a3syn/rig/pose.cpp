#include "a3syn/rig/pose.h"

#include <cmath>
#include <numbers>

namespace a3syn {

double Similarity::scale() const { return std::exp(log_scale); }

Mat4 Similarity::matrix() const {
  Mat4 M = Mat4::Identity();
  M.topLeftCorner<3, 3>() = rotation_from_axis_angle(rotation) * scale();
  M.topRightCorner<3, 1>() = translation;
  return M;
}

Vec3 Similarity::apply(const Vec3& x) const {
  return translation + rotation_from_axis_angle(rotation) * (scale() * x);
}

std::vector<Vec3> Similarity::apply(const std::vector<Vec3>& points) const {
  const Mat3 R = rotation_from_axis_angle(rotation);
  const double s = scale();
  std::vector<Vec3> out;
  out.reserve(points.size());
  for (const Vec3& x : points) out.push_back(translation + R * (s * x));  // as apply(x)
  return out;
}

Similarity Similarity::from_yaw(double scale, double yaw_deg, const Vec3& translation) {
  Similarity s;
  s.translation = translation;
  s.rotation = Vec3(0, yaw_deg * std::numbers::pi / 180.0, 0);
  s.log_scale = std::log(scale);
  return s;
}

RigState rest_state(const RiggedAsset& asset) {
  RigState state;
  state.locals.resize(asset.nodes.size());
  state.morph_weights.resize(asset.nodes.size());
  for (std::size_t i = 0; i < asset.nodes.size(); ++i) {
    const Node& n = asset.nodes[i];
    LocalTransform& l = state.locals[i];
    l.translation = n.translation;
    l.rotation = n.rotation;
    l.scale = n.scale;
    l.use_matrix = n.has_matrix;
    l.matrix = n.matrix;
  }
  return state;
}

Mat4 local_matrix(const LocalTransform& local, const Vec3& a, const Vec3& d) {
  const bool articulated = a.squaredNorm() > 0.0;
  if (local.use_matrix) {
    Mat4 M = local.matrix;
    if (articulated) {
      Mat4 E = Mat4::Identity();
      E.topLeftCorner<3, 3>() = rotation_from_axis_angle(a);
      M = M * E;
    }
    M.topRightCorner<3, 1>() += d;
    return M;
  }
  Mat3 R = local.rotation.normalized().toRotationMatrix();
  if (articulated) R = R * rotation_from_axis_angle(a);
  Mat4 M = Mat4::Identity();
  M.topLeftCorner<3, 3>() = R * local.scale.asDiagonal();
  M.topRightCorner<3, 1>() = local.translation + d;
  return M;
}

}  // namespace a3syn
