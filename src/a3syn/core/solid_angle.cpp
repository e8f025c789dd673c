#include "a3syn/core/solid_angle.h"

#include <algorithm>
#include <cmath>

namespace a3syn {

namespace {

//! Van Oosterom and Strackee: the solid angle is 2 atan2(num, den). False in the triangle's
//! plane (inside it too), where the principal value is 0, not atan2(0, -)'s 2pi.
inline bool solid_angle_terms(const Vec3& p, const Vec3& a, const Vec3& b, const Vec3& c,
                              double& num, double& den) {
  const Vec3 x = a - p, y = b - p, z = c - p;
  const double lx = x.norm(), ly = y.norm(), lz = z.norm();
  num = x.dot(y.cross(z));
  const double scale = lx * ly * lz;
  if (!(std::abs(num) > 1e-14 * scale)) return false;
  den = scale + x.dot(y) * lz + x.dot(z) * ly + y.dot(z) * lx;
  return true;
}

// atan2 from a minimax cubic in a^2 for atan on [0, 1] (max error about 1e-5 rad).
inline double fast_atan2(double y, double x) {
  const double ax = std::abs(x), ay = std::abs(y);
  const double mx = std::max(ax, ay), mn = std::min(ax, ay);
  if (!(mx > 0)) return 0.0;
  const double a = mn / mx;
  const double s = a * a;
  double r = ((-0.0464964749 * s + 0.15931422) * s - 0.327622764) * s * a + a;
  if (ay > ax) r = 1.57079632679489661923 - r;
  if (x < 0) r = 3.14159265358979323846 - r;
  return y < 0 ? -r : r;
}

}  // namespace

double triangle_solid_angle(const Vec3& p, const Vec3& a, const Vec3& b, const Vec3& c) {
  double num = 0.0, den = 0.0;
  // num < 0 when p is on the front side, so the front gets a negative angle.
  return solid_angle_terms(p, a, b, c, num, den) ? 2.0 * std::atan2(num, den) : 0.0;
}

double triangle_solid_angle_fast(const Vec3& p, const Vec3& a, const Vec3& b, const Vec3& c) {
  double num = 0.0, den = 0.0;
  return solid_angle_terms(p, a, b, c, num, den) ? 2.0 * fast_atan2(num, den) : 0.0;
}

}  // namespace a3syn
