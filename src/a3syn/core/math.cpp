#include "a3syn/core/math.h"

#include <cmath>

namespace a3syn {

Mat3 rotation_from_axis_angle(const Vec3& a) {
  const double theta = a.norm();
  if (theta < 1e-12) {
    // First-order expansion keeps the map smooth at zero.
    Mat3 K;
    K << 0, -a.z(), a.y(), a.z(), 0, -a.x(), -a.y(), a.x(), 0;
    return Mat3::Identity() + K;
  }
  return Eigen::AngleAxisd(theta, a / theta).toRotationMatrix();
}

Vec3 axis_angle_from_rotation(const Mat3& R) {
  Eigen::AngleAxisd aa(R);
  return aa.axis() * aa.angle();
}

Mat4 compose_trs(const Vec3& t, const Quat& r, const Vec3& s) {
  Mat4 M = Mat4::Identity();
  M.topLeftCorner<3, 3>() = r.normalized().toRotationMatrix() * s.asDiagonal();
  M.topRightCorner<3, 1>() = t;
  return M;
}

}  // namespace a3syn
