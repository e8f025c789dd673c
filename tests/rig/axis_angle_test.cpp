// normalized_axis_angle: the same rotation, its angle in [0, pi], short angles untouched.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "a3syn/rig/axis_angle.h"

using namespace a3syn;

TEST(AxisAngle, NormalisedAnglesAreAtMostPiAndTheRotationIsKept) {
  constexpr double pi = std::numbers::pi;
  const Vec3 axes[] = {Vec3::UnitX(), Vec3(1, 2, -3).normalized(),
                       Vec3(-0.3, 0.1, 0.9).normalized()};
  for (const Vec3& n : axes)
    for (double angle : {0.0, 0.3, 3.0, 3.3, 4.5, 2 * pi, 2 * pi + 0.2, 3 * pi - 0.1, 11.7, -5.0}) {
      const Vec3 a = angle * n;
      const Vec3 b = normalized_axis_angle(a);
      EXPECT_LE(b.norm(), pi + 1e-12) << angle;
      EXPECT_LT((rotation_from_axis_angle(a) - rotation_from_axis_angle(b)).norm(), 1e-9)
          << "angle " << angle;
      if (std::abs(angle) <= pi) {
        EXPECT_EQ(a, b);
      }
    }
  // 4.5 rad about x is 2 pi - 4.5 about -x.
  const Vec3 b = normalized_axis_angle(Vec3(4.5, 0, 0));
  EXPECT_NEAR(b.x(), -(2 * std::numbers::pi - 4.5), 1e-12);
}
