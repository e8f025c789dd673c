#include <gtest/gtest.h>

#include <random>

#include "a3syn/asset/triangle_mesh.h"
#include "a3syn/core/errors.h"
#include "a3syn/core/random_vec.h"
#include "a3syn/scene/scene_sdf.h"
#include "fixtures.h"
#include "support/sanitized.h"

namespace a3syn {
namespace {

using test::box_mesh;
using test::plane_mesh;

TriangleMesh two_boxes() {
  TriangleMesh m = box_mesh(Vec3(-1, -1, -1), Vec3(0.5, 0.5, 0.5));
  append_mesh(m, box_mesh(Vec3(-0.2, -0.3, -0.1), Vec3(1, 0.9, 0.8)));
  return m;
}

struct Case {
  const char* name;
  TriangleMesh mesh;
  SdfOptions options;
};

std::vector<Case> procedural_cases() {
  std::vector<Case> cases;
  SdfOptions o;
  o.resolution = 64;
  o.padding_voxels = 4;
  cases.push_back({"closed_box", box_mesh(Vec3(-1, -0.5, -0.7), Vec3(1, 0.5, 0.7)), o});
  cases.push_back({"open_box", box_mesh(Vec3(-1, -0.5, -0.7), Vec3(1, 0.5, 0.7), true), o});
  cases.push_back({"two_boxes", two_boxes(), o});
  SdfOptions around = o;
  around.around = Vec3(0.1, 0.2, -0.1);
  around.radius = 1.5;
  cases.push_back({"plane", plane_mesh(1.0, 0.0, 3), around});
  return cases;
}

// Every grid point against brute force: magnitude, and the sign farther than half a voxel.
// Sanitized, every second point along each axis (an eighth of them, on the same grids): the
// brute force over all of them ran over 4 minutes under ASan (load 14; ctest allows 10).
TEST(SceneSdfProcedural, GridPointsMatchBruteForce) {
  const int stride = test::kSanitized ? 2 : 1;
  for (const Case& c : procedural_cases()) {
    const SceneSdf sdf = build_scene_sdf(c.mesh, c.options);
    const SdfGrid& g = sdf.grid();
    const double diag = (g.max_corner() - g.origin).norm();
    double worst = 0;
    std::size_t wrong_sign = 0, checked_sign = 0, points = 0;
    for (int k = 0; k < g.dims[2]; k += stride)
      for (int j = 0; j < g.dims[1]; j += stride)
        for (int i = 0; i < g.dims[0]; i += stride) {
          ++points;
          const test::BruteSample r = test::brute_force(c.mesh, g.point(i, j, k));
          const double v = sdf.at(i, j, k);
          worst = std::max(worst, std::abs(std::abs(v) - r.distance));
          // Decisive points only: farther than half a voxel, and w not within the fast
          // winding number's accuracy of the threshold (open sheets' sign surfaces).
          if (r.distance > 0.5 * g.voxel && r.sign != 0 && r.margin > test::kWindingTolerance) {
            ++checked_sign;
            if ((v < 0 ? -1 : 1) != r.sign) ++wrong_sign;
          }
        }
    std::printf(
        "%-10s grid %dx%dx%d: worst |d| error %.2e (%.1e of diag), %zu decisive signs, %zu wrong\n",
        c.name, g.dims[0], g.dims[1], g.dims[2], worst, worst / diag, checked_sign, wrong_sign);
    EXPECT_LE(worst, 1e-5 * diag) << c.name;
    EXPECT_EQ(wrong_sign, 0u) << c.name << " of " << checked_sign;
    EXPECT_GT(checked_sign, points / 2) << c.name;
  }
}

// Sign rule on the cases the issue names.
TEST(SceneSdfProcedural, SignRule) {
  const std::vector<Case> cases = procedural_cases();
  const SceneSdf closed = build_scene_sdf(cases[0].mesh, cases[0].options);
  EXPECT_LT(closed.sample(Vec3(0, 0, 0)), -0.4);
  EXPECT_GT(closed.sample(Vec3(0, 0.9, 0)), 0.3);
  const SceneSdf open = build_scene_sdf(cases[1].mesh, cases[1].options);
  EXPECT_LT(open.sample(Vec3(0, -0.3, 0)), 0);  // inside, near the floor
  EXPECT_GT(open.sample(Vec3(1.3, 0, 0)), 0);   // beside the box
  const SceneSdf both = build_scene_sdf(cases[2].mesh, cases[2].options);
  EXPECT_LT(both.sample(Vec3(0.7, 0.6, 0.6)), 0);  // only in the second box
  EXPECT_LT(both.sample(Vec3(0.4, 0.4, 0.4)), 0);  // in both, near faces inside the other
  EXPECT_GT(both.sample(Vec3(0.9, -0.8, -0.8)), 0);
  const SceneSdf plane = build_scene_sdf(cases[3].mesh, cases[3].options);
  EXPECT_NEAR(plane.sample(Vec3(0.1, -0.5, 0.2)), -0.5, 1e-6);
  EXPECT_NEAR(plane.sample(Vec3(0.1, 0.7, 0.2)), 0.7, 1e-6);
}

// Between grid points the trilinear value is within one voxel diagonal of the exact field,
// wherever the exact field is continuous over the cell. Open sheets make it jump away from
// the surface (beyond a plane's edge, across an open box's mouth): cells with a corner of
// the other sign that no zero crossing can explain (|psi(p)| + |psi(corner)| > |p - corner|,
// so the segment between them misses the surface) are skipped, and counted.
TEST(SceneSdfProcedural, SamplesBetweenGridPoints) {
  std::mt19937 rng(7);
  for (const Case& c : procedural_cases()) {
    const SceneSdf sdf = build_scene_sdf(c.mesh, c.options);
    const SdfGrid& g = sdf.grid();
    std::uniform_real_distribution<double> u(0, 1);
    double worst = 0;
    int jumps = 0, tested = 0;
    const double diag = std::sqrt(3.0) * g.voxel;
    for (int s = 0; s < 2000; ++s) {
      const Vec3 p = g.origin + (g.max_corner() - g.origin).cwiseProduct(random_vec3(u, rng));
      const test::BruteSample r = test::brute_force(c.mesh, p);
      if (r.sign == 0) continue;
      const Eigen::Vector3i cell = ((p - g.origin) / g.voxel)
                                       .array()
                                       .floor()
                                       .cast<int>()
                                       .matrix()
                                       .cwiseMin(g.dims - Eigen::Vector3i::Constant(2));
      bool jump = false;
      for (int corner = 0; corner < 8; ++corner) {
        const Vec3 q = g.point(cell[0] + (corner & 1), cell[1] + ((corner >> 1) & 1),
                               cell[2] + ((corner >> 2) & 1));
        const test::BruteSample rc = test::brute_force(c.mesh, q);
        jump |= rc.sign != r.sign && rc.distance + r.distance > (q - p).norm();
      }
      if (jump) {
        ++jumps;
        continue;
      }
      ++tested;
      worst = std::max(worst, std::abs(sdf.sample(p) - r.sign * r.distance));
    }
    std::printf(
        "%-10s between grid points: worst error %.4f (voxel diagonal %.4f), %d tested, %d across "
        "jumps\n",
        c.name, worst, diag, tested, jumps);
    EXPECT_LE(worst, diag) << c.name;
    EXPECT_GT(tested, 1800) << c.name << ": " << jumps << " samples in cells across a jump";
  }
}

TEST(SceneSdfProcedural, GradientMatchesFiniteDifferences) {
  const std::vector<Case> cases = procedural_cases();
  const SceneSdf sdf = build_scene_sdf(cases[0].mesh, cases[0].options);
  const SdfGrid& g = sdf.grid();
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> u(-1.3, 1.3);
  const double eps = 1e-6 * g.voxel;
  for (int s = 0; s < 500; ++s) {
    // Inside and well outside the grid; skip points within eps of a cell face (kinks).
    const Vec3 r = random_vec3(u, rng);
    const Vec3 p(r.x() * 1.5, r.y(), r.z() * 1.2);
    Vec3 grad;
    sdf.sample(p, grad);
    const Vec3 cell = (p - g.origin) / g.voxel;
    bool near_face = false;
    for (int a = 0; a < 3; ++a) near_face |= std::abs(cell[a] - std::round(cell[a])) < 1e-3;
    if (near_face) continue;
    for (int a = 0; a < 3; ++a) {
      Vec3 d = Vec3::Zero();
      d[a] = eps;
      const double fd = (sdf.sample(p + d) - sdf.sample(p - d)) / (2 * eps);
      EXPECT_NEAR(grad[a], fd, 1e-5 * std::max(1.0, std::abs(fd)))
          << p.transpose() << " axis " << a;
    }
  }
}

// Unit length more than two voxels from the surface where the nearest feature is flat (a
// plane; a box's face regions). Near a box's edges and corners the exact field is a
// cylinder or sphere, and trilinear interpolation shortens the gradient by about
// (cell diagonal / distance)^2 / 2: 5% needs about six voxels there, tested separately.
TEST(SceneSdfProcedural, GradientUnitLengthAwayFromSurface) {
  const std::vector<Case> cases = procedural_cases();
  for (int which : {0, 3}) {
    const SceneSdf sdf = build_scene_sdf(cases[static_cast<std::size_t>(which)].mesh,
                                         cases[static_cast<std::size_t>(which)].options);
    const SdfGrid& g = sdf.grid();
    std::mt19937 rng(11);
    std::uniform_real_distribution<double> u(0, 1);
    int tested = 0;
    for (int s = 0; s < 4000; ++s) {
      const Vec3 p = g.origin + (g.max_corner() - g.origin).cwiseProduct(random_vec3(u, rng));
      Vec3 grad;
      const double v = sdf.sample(p, grad);
      if (which == 0 ? v < 2 * g.voxel : std::abs(v) < 2 * g.voxel) continue;
      if (which == 0) {
        // Face region of the box [-1,1]x[-0.5,0.5]x[-0.7,0.7]: one coordinate outside,
        // the others inside by a voxel (so the whole cell is in it), or six voxels away.
        const Vec3 half(1, 0.5, 0.7);
        int outside = 0;
        bool margin = true;
        for (int a = 0; a < 3; ++a) {
          if (std::abs(p[a]) > half[a])
            ++outside;
          else if (std::abs(p[a]) > half[a] - g.voxel)
            margin = false;
        }
        if (!(outside == 1 && margin) && v < 6 * g.voxel) continue;
      }
      // Beyond the plane's edge its sign jumps across the plane's extension.
      if (which == 3 && (std::abs(p.x()) > 1 - g.voxel || std::abs(p.z()) > 1 - g.voxel)) continue;
      ++tested;
      EXPECT_NEAR(grad.norm(), 1.0, 0.05)
          << cases[static_cast<std::size_t>(which)].name << " at " << p.transpose();
    }
    EXPECT_GT(tested, 500);
  }
}

TEST(SceneSdfProcedural, OutsideTheGridAddsTheDistanceToTheBox) {
  const std::vector<Case> cases = procedural_cases();
  const SceneSdf sdf = build_scene_sdf(cases[0].mesh, cases[0].options);
  const SdfGrid& g = sdf.grid();
  const Vec3 border(g.max_corner().x(), 0.1, 0.2);
  const Vec3 far = border + Vec3(3.0, 0, 0);
  Vec3 grad;
  EXPECT_NEAR(sdf.sample(far, grad), sdf.sample(border) + 3.0, 1e-12);
  EXPECT_NEAR(grad.x(), 1.0, 1e-12);
  const Vec3 corner = g.max_corner() + Vec3(1, 2, 2);
  EXPECT_NEAR(sdf.sample(corner), sdf.sample(g.max_corner()) + 3.0, 1e-12);
}

TEST(SceneSdfProcedural, BadInput) {
  SdfOptions o;
  TriangleMesh empty;
  EXPECT_THROW(build_scene_sdf(empty, o), InvalidInput);
  TriangleMesh nan = box_mesh(Vec3(0, 0, 0), Vec3(1, 1, 1));
  nan.vertices[3].x() = std::nan("");
  EXPECT_THROW(build_scene_sdf(nan, o), InvalidInput);
  const TriangleMesh box = box_mesh(Vec3(0, 0, 0), Vec3(1, 1, 1));
  o.resolution = 0;
  EXPECT_THROW(build_scene_sdf(box, o), InvalidInput);
  o.resolution = 1;
  EXPECT_THROW(build_scene_sdf(box, o), InvalidInput);
  o.resolution = 100000;
  try {
    build_scene_sdf(box, o);
    FAIL() << "a 100000^3 grid was accepted";
  } catch (const InvalidInput& e) {
    EXPECT_NE(std::string(e.what()).find("would need"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("PiB"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace a3syn
