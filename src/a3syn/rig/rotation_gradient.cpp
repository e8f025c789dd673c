#include "a3syn/rig/rotation_gradient.h"

namespace a3syn {

namespace {
Mat3 skew(const Vec3& v) {
  Mat3 K;
  K << 0, -v.z(), v.y(), v.z(), 0, -v.x(), -v.y(), v.x(), 0;
  return K;
}
}  // namespace

std::array<Mat3, 3> rotation_derivatives(const Vec3& a) {
  std::array<Mat3, 3> d;
  const double n2 = a.squaredNorm();
  if (n2 < 1e-14) {
    // R = I + [a] + [a]^2/2 + O(|a|^3): derivative [e_k] + ([e_k][a] + [a][e_k]) / 2, error
    // O(|a|^2).
    const Mat3 A = skew(a);
    for (int k = 0; k < 3; ++k) {
      const Mat3 E = skew(Vec3::Unit(k));
      d[k] = E + 0.5 * (E * A + A * E);
    }
    return d;
  }
  const Mat3 R = rotation_from_axis_angle(a);
  const Mat3 A = skew(a);
  // Gallego and Yezzi's dR/da_k = (a_k [a] + [a x (I - R) e_k]) R / |a|^2.
  for (int k = 0; k < 3; ++k) d[k] = (a[k] * A + skew(a.cross(Vec3::Unit(k) - R.col(k)))) * R / n2;
  return d;
}

Vec3 rotation_vjp(const Vec3& a, const Mat3& G) {
  const auto d = rotation_derivatives(a);
  return Vec3(G.cwiseProduct(d[0]).sum(), G.cwiseProduct(d[1]).sum(), G.cwiseProduct(d[2]).sum());
}

}  // namespace a3syn
