#include <gtest/gtest.h>

#include <numbers>

#include "a3syn/core/bounding_box.h"
#include "a3syn/core/math.h"

using namespace a3syn;

TEST(Math, AxisAngleRoundTrip) {
  const Vec3 a(0.3, -1.1, 0.7);
  const Mat3 R = rotation_from_axis_angle(a);
  EXPECT_NEAR((R * R.transpose() - Mat3::Identity()).norm(), 0.0, 1e-12);
  EXPECT_NEAR((axis_angle_from_rotation(R) - a).norm(), 0.0, 1e-10);
}

TEST(Math, AxisAngleQuarterTurnAboutY) {
  const Mat3 R = rotation_from_axis_angle(Vec3(0, std::numbers::pi / 2, 0));
  // +X goes to -Z under a right-handed quarter turn about +Y.
  EXPECT_NEAR((R * Vec3::UnitX() - Vec3(0, 0, -1)).norm(), 0.0, 1e-12);
}

TEST(Math, ComposeTrsAppliesScaleThenRotationThenTranslation) {
  const Mat4 M = compose_trs(
      Vec3(1, 2, 3), Quat(Eigen::AngleAxisd(std::numbers::pi / 2, Vec3::UnitZ())), Vec3(2, 1, 1));
  const Vec4 p = M * Vec4(1, 0, 0, 1);
  EXPECT_NEAR((p.head<3>() - Vec3(1, 4, 3)).norm(), 0.0, 1e-12);
}

TEST(Math, BboxDiagonal) {
  EXPECT_DOUBLE_EQ(bbox_diagonal({Vec3(0, 0, 0), Vec3(3, 4, 0), Vec3(1, 1, 0)}), 5.0);
  EXPECT_DOUBLE_EQ(bbox_diagonal({Vec3(1, 1, 1)}), 0.0);
  EXPECT_DOUBLE_EQ(bbox_diagonal({}), 0.0);
}

TEST(Math, BoundingBox) {
  const std::vector<Vec3> p = {Vec3(1, -2, 0), Vec3(-1, 4, 2), Vec3(0, 0, 1)};
  const BoundingBox b = bounding_box(p);
  EXPECT_FALSE(b.empty());
  EXPECT_EQ(b.lo, Vec3(-1, -2, 0));
  EXPECT_EQ(b.hi, Vec3(1, 4, 2));
  EXPECT_EQ(b.center(), Vec3(0, 1, 1));
  EXPECT_EQ(b.size(), Vec3(2, 6, 2));
  EXPECT_TRUE(bounding_box(std::vector<Vec3>{}).empty());
}
