#include <gtest/gtest.h>

#include "a3syn/core/camera.h"
#include "a3syn/core/errors.h"

namespace a3syn {
namespace {

Camera test_camera() {
  Camera c = camera_from_fov(640, 480, 50);
  c.cx = 322.5;  // off-centre principal point and unequal focal lengths catch swapped terms
  c.fx *= 1.1;
  look_at(c, Vec3(1.5, 2.0, 4.0), Vec3(0.2, 0.3, -0.4), Vec3::UnitY());
  return c;
}

TEST(Camera, ConventionMinusZForwardYUp) {
  Camera c = camera_from_fov(200, 100, 60);
  look_at(c, Vec3(0, 0, 5), Vec3::Zero());
  double depth = 0;
  const Vec2 centre = project(c, Vec3::Zero(), &depth);
  EXPECT_NEAR(centre.x(), 100, 1e-12);
  EXPECT_NEAR(centre.y(), 50, 1e-12);
  EXPECT_NEAR(depth, 5, 1e-12);
  EXPECT_GT(project(c, Vec3(1, 0, 0)).x(), 100);  // +X is to the right
  EXPECT_LT(project(c, Vec3(0, 1, 0)).y(), 50);   // +Y is up, v grows downwards
  EXPECT_NEAR((c.position() - Vec3(0, 0, 5)).norm(), 0, 1e-12);
  // Vertical field of view: a point at the top edge of the view lands on v = 0.
  EXPECT_NEAR(project(c, Vec3(0, 5 * std::tan(30 * 3.141592653589793 / 180), 0)).y(), 0, 1e-9);
}

TEST(Camera, JacobianMatchesFiniteDifferences) {
  const Camera c = test_camera();
  const Vec3 pts[] = {Vec3(0.1, 0.2, -0.3), Vec3(-0.7, 1.1, 0.4), Vec3(0.9, -0.5, -1.2)};
  for (const Vec3& x : pts) {
    const Eigen::Matrix<double, 2, 3> J = project_jacobian(c, x);
    const double h = 1e-6;
    for (int k = 0; k < 3; ++k) {
      Vec3 xp = x, xm = x;
      xp[k] += h;
      xm[k] -= h;
      const Vec2 fd = (project(c, xp) - project(c, xm)) / (2 * h);
      EXPECT_NEAR(J(0, k), fd.x(), 1e-5 * (1 + std::abs(fd.x()))) << "column " << k;
      EXPECT_NEAR(J(1, k), fd.y(), 1e-5 * (1 + std::abs(fd.y()))) << "column " << k;
    }
  }
}

TEST(Camera, PixelRayInvertsProject) {
  const Camera c = test_camera();
  const Vec3 d = pixel_ray(c, 100.25, 411.5);
  const Vec3 x = c.position() + 3.7 * d;
  double depth = 0;
  const Vec2 uv = project(c, x, &depth);
  EXPECT_NEAR(uv.x(), 100.25, 1e-9);
  EXPECT_NEAR(uv.y(), 411.5, 1e-9);
  EXPECT_NEAR(depth, 3.7, 1e-12);
}

TEST(Camera, ScaledCameraKeepsTheView) {
  const Camera c = test_camera();
  const Camera s = scaled_camera(c, 3);
  EXPECT_EQ(s.width, 1920);
  const Vec3 x(0.3, 0.1, 0.2);
  EXPECT_NEAR((project(s, x) - 3 * project(c, x)).norm(), 0, 1e-9);
}

TEST(Camera, BadInput) {
  EXPECT_THROW(camera_from_fov(0, 100, 50), InvalidInput);
  EXPECT_THROW(camera_from_fov(100, -1, 50), InvalidInput);
  EXPECT_THROW(camera_from_fov(100, 100, 180), InvalidInput);
  EXPECT_THROW(camera_from_focal(100, 100, 0, 10), InvalidInput);
  Camera c = camera_from_fov(10, 10, 40);
  EXPECT_THROW(look_at(c, Vec3::Ones(), Vec3::Ones()), InvalidInput);
  EXPECT_THROW(scaled_camera(c, 0), InvalidInput);
}

TEST(Camera, LookAtStraightDownIsFinite) {
  Camera c = camera_from_fov(64, 64, 40);
  look_at(c, Vec3(0, 5, 0), Vec3::Zero());
  EXPECT_TRUE(c.R.allFinite());
  EXPECT_NEAR((c.R * c.R.transpose() - Mat3::Identity()).norm(), 0, 1e-12);
  EXPECT_NEAR((project(c, Vec3::Zero()) - Vec2(32, 32)).norm(), 0, 1e-9);
}

}  // namespace
}  // namespace a3syn
