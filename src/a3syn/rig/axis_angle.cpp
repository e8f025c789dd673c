#include "a3syn/rig/axis_angle.h"

#include <cmath>
#include <numbers>

namespace a3syn {

Vec3 normalized_axis_angle(const Vec3& a) {
  constexpr double pi = std::numbers::pi;
  const double angle = a.norm();
  if (!(angle > pi)) return a;                // also NaN: passed on for the caller's checks to see
  double wrapped = std::fmod(angle, 2 * pi);  // [0, 2 pi): whole turns are the identity
  Vec3 axis = a / angle;
  if (wrapped > pi) {  // theta about n == (2 pi - theta) about -n
    wrapped = 2 * pi - wrapped;
    axis = -axis;
  }
  return axis * wrapped;
}

}  // namespace a3syn
