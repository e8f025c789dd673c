#pragma once
// Random vectors drawn one component at a time, in a fixed order.
#include "a3syn/core/math.h"

namespace a3syn {

//! Three draws from dist, z first, then y, then x. Vec3(u(rng), u(rng), u(rng)) evaluates its
//! arguments in an unspecified order (GCC right to left, clang left to right), so the two
//! compilers drew different vectors from one seed: CI's clang sanitizer build ran other test
//! fixtures and benchmark inputs than the GCC Release build. GCC's order, so the Release
//! build's draws, the ones the tests and benchmarks were tuned on, stay as they were.
template <class Dist, class Rng>
Vec3 random_vec3(Dist& dist, Rng& rng) {
  const double z = dist(rng);
  const double y = dist(rng);
  const double x = dist(rng);
  return Vec3(x, y, z);
}

//! Two draws, y first (GCC's order of Vec2(u(rng), u(rng))): see random_vec3.
template <class Dist, class Rng>
Vec2 random_vec2(Dist& dist, Rng& rng) {
  const double y = dist(rng);
  const double x = dist(rng);
  return Vec2(x, y);
}

}  // namespace a3syn
