// A lazily built grid (SdfOptions::lazy) against the eager build of the same mesh: every
// value read before, during and after it fills in is the eager value, bit for bit, also when
// several threads fill it at once; its Lipschitz bound holds throughout.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <limits>
#include <random>
#include <thread>

#include "a3syn/scene/scene_mesh.h"
#include "a3syn/scene/scene_sdf.h"
#include "fixtures.h"
#include "support/shared_data.h"

namespace a3syn {
namespace {

// Bit patterns, so that -0.0 != 0.0 and a NaN equals itself.
std::uint64_t bits(double v) {
  std::uint64_t b;
  std::memcpy(&b, &v, sizeof b);
  return b;
}

// Points across the grid box and a little beyond it (the outside extension), plus every
// corner of some cells that straddle brick borders (indices 7 | 8 along each axis).
std::vector<Vec3> probe_points(const SdfGrid& g, int n, unsigned seed) {
  std::mt19937 rng(seed);
  const Vec3 lo = g.origin, hi = g.max_corner(), pad = 0.05 * (hi - lo);
  std::vector<Vec3> points;
  for (int s = 0; s < n; ++s) {
    Vec3 p;
    for (int a = 0; a < 3; ++a)
      p[a] = std::uniform_real_distribution<double>(lo[a] - pad[a], hi[a] + pad[a])(rng);
    points.push_back(p);
  }
  for (int t = 0; t < 8; ++t) {
    const Vec3 f(0.25 + 0.5 * (t & 1), 0.25 + 0.5 * ((t >> 1) & 1), 0.25 + 0.5 * ((t >> 2) & 1));
    points.push_back(g.point(7, 7, 7) + g.voxel * f);
  }
  return points;
}

void expect_same_samples(const SceneSdf& lazy, const SceneSdf& eager,
                         const std::vector<Vec3>& points, const char* what) {
  std::vector<double> a(points.size()), b(points.size());
  lazy.values(points, a);
  eager.values(points, b);
  std::size_t differ = 0;
  for (std::size_t i = 0; i < points.size(); ++i) {
    Vec3 ga, gb;
    const double va = lazy.sample(points[i], ga), vb = eager.sample(points[i], gb);
    if (bits(a[i]) != bits(b[i]) || bits(va) != bits(vb) || bits(va) != bits(a[i])) ++differ;
    for (int k = 0; k < 3; ++k)
      if (bits(ga[k]) != bits(gb[k])) ++differ;
  }
  EXPECT_EQ(differ, 0u) << what;
}

// The whole comparison for one mesh: samples first (a few bricks), then a ball, then grid
// points one by one, then everything.
void check_lazy_matches_eager(const TriangleMesh& mesh, SdfOptions o, const char* name) {
  o.lazy = false;
  const SceneSdf eager = build_scene_sdf(mesh, o);
  o.lazy = true;
  const SceneSdf lazy = build_scene_sdf(mesh, o);
  const SdfGrid& g = eager.grid();
  ASSERT_EQ(lazy.grid().dims, g.dims) << name;
  ASSERT_EQ(lazy.grid().origin, g.origin) << name;
  EXPECT_EQ(eager.computed_bricks(), eager.brick_count()) << name;
  EXPECT_EQ(lazy.computed_bricks(), 0u) << name;
  const double exact_lipschitz = eager.lipschitz_bound();
  EXPECT_EQ(bits(exact_lipschitz), bits(trilinear_lipschitz(eager.sampler()))) << name;
  EXPECT_GE(lazy.lipschitz_bound(), exact_lipschitz) << name;

  expect_same_samples(lazy, eager, probe_points(g, 40, 3), name);
  const std::size_t after_samples = lazy.computed_bricks();
  EXPECT_GT(after_samples, 0u) << name;
  EXPECT_LT(after_samples, lazy.brick_count()) << name;
  EXPECT_GE(lazy.lipschitz_bound(), exact_lipschitz) << name;
  EXPECT_EQ(lazy.computed_bricks(), after_samples) << name << ": the bound computed bricks";

  const Vec3 centre = 0.5 * (g.origin + g.max_corner());
  lazy.compute_ball(centre, 4 * g.voxel);
  EXPECT_GT(lazy.computed_bricks(), after_samples) << name;
  expect_same_samples(lazy, eager, probe_points(g, 20, 4), name);

  std::mt19937 rng(9);
  std::size_t differ = 0;
  for (int s = 0; s < 20; ++s) {
    const int i = std::uniform_int_distribution<int>(0, g.dims[0] - 1)(rng);
    const int j = std::uniform_int_distribution<int>(0, g.dims[1] - 1)(rng);
    const int k = std::uniform_int_distribution<int>(0, g.dims[2] - 1)(rng);
    if (lazy.at(i, j, k) != eager.at(i, j, k)) ++differ;
  }
  EXPECT_EQ(differ, 0u) << name;
  EXPECT_LT(lazy.computed_bricks(), lazy.brick_count()) << name;
  EXPECT_GE(lazy.lipschitz_bound(), exact_lipschitz) << name;

  // values() completes the grid: the same bytes as the eager build, and the same bound.
  const std::vector<float>& all = lazy.values();
  EXPECT_EQ(lazy.computed_bricks(), lazy.brick_count()) << name;
  ASSERT_EQ(all.size(), eager.values().size()) << name;
  EXPECT_EQ(std::memcmp(all.data(), eager.values().data(), all.size() * sizeof(float)), 0) << name;
  EXPECT_EQ(bits(lazy.lipschitz_bound()), bits(exact_lipschitz)) << name;
}

TEST(SceneSdfLazy, MatchesEagerOnSceneBuiltInCode) {
  // An open box (signs from the rule, not from a closed surface) and a plane crossing it,
  // on a grid whose sides are not multiples of the brick size (a partial last brick).
  TriangleMesh mesh = test::box_mesh(Vec3(-1, -0.5, -0.7), Vec3(1, 0.5, 0.7), true);
  append_mesh(mesh, test::plane_mesh(1.5, -0.2, 3));
  SdfOptions o;
  o.resolution = 45;
  check_lazy_matches_eager(mesh, o, "open box + plane");
  SdfOptions around;
  around.resolution = 40;
  around.around = Vec3(0.3, 0.1, -0.2);
  around.radius = 0.9;
  check_lazy_matches_eager(mesh, around, "open box + plane, around");
}

TEST(SceneSdfLazy, MatchesEagerOnSharedLivingRoom) {
  A3SYN_REQUIRE_SHARED();
  const TriangleMesh mesh =
      load_scene_mesh(test::shared_dir() / "assets" / "scenes" / "living_room.glb");
  // A cube around the table, as the pipeline builds one around an object there (coarser).
  SdfOptions o;
  o.resolution = 48;
  o.around = Vec3(0.0, 0.8, 0.0);
  o.radius = 0.9;
  check_lazy_matches_eager(mesh, o, "living_room");
}

TEST(SceneSdfLazy, ThreadsFillingOneGridReadEagerValues) {
  TriangleMesh mesh = test::box_mesh(Vec3(-1, -0.5, -0.7), Vec3(1, 0.5, 0.7), true);
  SdfOptions o;
  o.resolution = 40;
  const SceneSdf eager = build_scene_sdf(mesh, o);
  o.lazy = true;
  const SceneSdf lazy = build_scene_sdf(mesh, o);
  const std::vector<Vec3> points = probe_points(eager.grid(), 2000, 11);
  std::vector<double> want(points.size());
  eager.values(points, want);
  // Every thread reads all points, in its own order, so they race for the same bricks.
  const int threads = 4;
  std::vector<std::size_t> differ(threads, 0);
  std::vector<std::thread> pool;
  for (int t = 0; t < threads; ++t)
    pool.emplace_back([&, t] {
      std::vector<std::size_t> order(points.size());
      for (std::size_t i = 0; i < order.size(); ++i) order[i] = i;
      std::shuffle(order.begin(), order.end(), std::mt19937(static_cast<unsigned>(t)));
      for (std::size_t i : order)
        if (bits(lazy.sample(points[i])) != bits(want[i])) ++differ[static_cast<std::size_t>(t)];
    });
  for (std::thread& th : pool) th.join();
  for (int t = 0; t < threads; ++t) EXPECT_EQ(differ[static_cast<std::size_t>(t)], 0u) << t;
  EXPECT_EQ(std::memcmp(lazy.values().data(), eager.values().data(),
                        eager.values().size() * sizeof(float)),
            0);
}

TEST(SceneSdfLazy, ComputeBallComputesTheBricksItMeets) {
  TriangleMesh mesh = test::box_mesh(Vec3(-1, -0.5, -0.7), Vec3(1, 0.5, 0.7));
  SdfOptions o;
  o.resolution = 64;  // 8 x 4 x 6 bricks of 8^3 over the 2 x 1 x 1.4 box (plus padding)
  o.lazy = true;
  const SceneSdf lazy = build_scene_sdf(mesh, o);
  const SdfGrid& g = lazy.grid();
  // Samples in a small ball inside one brick's points read that brick only.
  lazy.compute_ball(g.point(3, 3, 3), 0.5 * g.voxel);
  EXPECT_EQ(lazy.computed_bricks(), 1u);
  // In the cell between points 7 and 8 (each axis), they read the eight bricks around it.
  lazy.compute_ball(g.point(8, 8, 8) - Vec3::Constant(0.5 * g.voxel), 0.1 * g.voxel);
  EXPECT_EQ(lazy.computed_bricks(), 8u);
  // A ball around everything computes all of it.
  lazy.compute_ball(0.5 * (g.origin + g.max_corner()), (g.max_corner() - g.origin).norm());
  EXPECT_EQ(lazy.computed_bricks(), lazy.brick_count());
}

}  // namespace
}  // namespace a3syn

namespace a3syn {
namespace {

// A NaN coordinate reads the box's corner cell and gives NaN (before, the NaN became an index
// through an int conversion: a read far outside the grid, or the brick flags of a lazy grid).
TEST(SceneSdfLazy, ANanPointReadsInsideTheGridAndGivesNan) {
  const TriangleMesh mesh = test::box_mesh(Vec3(-1, -0.5, -0.7), Vec3(1, 0.5, 0.7), true);
  for (const bool lazy : {false, true}) {
    SdfOptions o;
    o.resolution = 24;
    o.lazy = lazy;
    const SceneSdf sdf = build_scene_sdf(mesh, o);
    const double nan = std::numeric_limits<double>::quiet_NaN();
    for (const Vec3& p : {Vec3(nan, 0, 0), Vec3(0, nan, 0), Vec3(0, 0, nan), Vec3(nan, nan, nan)}) {
      Vec3 g;
      EXPECT_TRUE(std::isnan(sdf.sample(p))) << lazy;
      EXPECT_TRUE(std::isnan(sdf.sample(p, g))) << lazy;
    }
  }
}

}  // namespace
}  // namespace a3syn
