// The eight shared scenes on 64^3 grids (32^3 under ASan) against brute force (a random subset
// of grid points for the big scene), and the target poses of the benchmark cases through the
// metrics.
#include <gtest/gtest.h>

#include <filesystem>
#include <map>
#include <nlohmann/json.hpp>
#include <random>

#include "a3syn/asset/load.h"
#include "a3syn/core/file_io.h"
#include "a3syn/rig/clip_sampling.h"
#include "a3syn/rig/forward_kinematics.h"
#include "a3syn/rig/lbs.h"
#include "a3syn/scene/metrics.h"
#include "a3syn/scene/scene_mesh.h"
#include "a3syn/scene/scene_sdf.h"
#include "fixtures.h"
#include "support/sanitized.h"
#include "support/shared_data.h"

namespace a3syn {
namespace {

const char* kScenes[] = {"bridge", "chair",   "fence",  "living_room",
                         "meadow", "rooftop", "stairs", "tree"};

TEST(SceneSdfShared, GridPointsMatchBruteForce) {
  A3SYN_REQUIRE_SHARED();
  for (const char* name : kScenes) {
    const TriangleMesh mesh =
        load_scene_mesh(test::shared_dir() / "assets" / "scenes" / (std::string(name) + ".glb"));
    SdfOptions o;
    // Under AddressSanitizer brute force runs about 10x slower (over 8 minutes for this test):
    // a 32^3 grid and a third of the points below keep every scene checked in CI's sanitizer
    // run (with 1'500'000 / triangles points: 527 s wall niced at load 13; with a third, 26 s
    // and 17 CPU-s at load 8).
    o.resolution = test::kSanitized ? 32 : 64;
    const SceneSdf sdf = build_scene_sdf(mesh, o);
    const SdfGrid& g = sdf.grid();
    const double diag = (g.max_corner() - g.origin).norm();
    // All points for small scenes; a few thousand random ones where brute force is slow.
    const std::size_t budget =
        test::kSanitized ? std::max<std::size_t>(200, 500'000 / mesh.triangle_count())
                         : std::max<std::size_t>(3000, 12'000'000 / mesh.triangle_count());
    std::vector<std::size_t> picks;
    if (g.point_count() <= budget) {
      for (std::size_t n = 0; n < g.point_count(); ++n) picks.push_back(n);
    } else {
      std::mt19937 rng(5);
      std::uniform_int_distribution<std::size_t> u(0, g.point_count() - 1);
      for (std::size_t n = 0; n < budget; ++n) picks.push_back(u(rng));
    }
    double worst = 0;
    std::size_t wrong = 0, checked = 0;
    for (std::size_t n : picks) {
      const int i = static_cast<int>(n % g.dims[0]);
      const int j = static_cast<int>((n / g.dims[0]) % g.dims[1]);
      const int k = static_cast<int>(n / (static_cast<std::size_t>(g.dims[0]) * g.dims[1]));
      const test::BruteSample r = test::brute_force(mesh, g.point(i, j, k));
      const double v = sdf.at(i, j, k);
      worst = std::max(worst, std::abs(std::abs(v) - r.distance));
      if (r.distance > 0.5 * g.voxel && r.sign != 0 && r.margin > test::kWindingTolerance) {
        ++checked;
        if ((v < 0 ? -1 : 1) != r.sign) ++wrong;
      }
    }
    std::printf(
        "%-12s %4zu triangles, grid %dx%dx%d, %zu points checked: worst |d| error %.2e (%.1e of "
        "diag), %zu decisive signs, %zu wrong\n",
        name, mesh.triangle_count(), g.dims[0], g.dims[1], g.dims[2], picks.size(), worst,
        worst / diag, checked, wrong);
    EXPECT_LE(worst, 1e-5 * diag) << name;
    EXPECT_EQ(wrong, 0u) << name << ": of " << checked << " decisive points";
    EXPECT_GT(checked, picks.size() / 2) << name;
  }
}

// Placement = translation + R_y(yaw) * scale * (world vertices at the clip pose). The grid is
// 128^3 around the placed object (radius: its bounding box half-diagonal + 0.2): the scenes'
// ground slabs are 0.2 thick, thinner than a voxel of a 128^3 grid over a 12-16 m scene,
// and trilinear interpolation across a slab thinner than a voxel lifts the top surface.
TEST(SceneSdfShared, BenchmarkTargetPosesMetrics) {
  A3SYN_REQUIRE_SHARED();
  const nlohmann::json cases = read_json_file(test::shared_dir() / "benchmark" / "cases.json");
  std::map<std::string, TriangleMesh> scenes;
  std::vector<PhysicalMetrics> all;
  std::size_t index = 0;
  for (const nlohmann::json& c : cases.at("cases")) {
    // Sanitized (CI's ASan build) every fourth case: the 20 took 485 s there, 22 s in Release.
    if (test::kSanitized && index++ % 4 != 0) continue;
    const std::string id = c.at("id").get<std::string>();
    const std::string scene = c.at("scene").get<std::string>();
    if (!scenes.count(scene)) scenes[scene] = load_scene_mesh(test::shared_dir() / scene);
    const RiggedAsset asset = load_asset(test::shared_dir() / c.at("object").get<std::string>());
    const nlohmann::json& t = c.at("target");
    const RigState state =
        sample_clip(asset, t.at("clip").get<std::string>(), t.at("time").get<double>());
    Pose pose;
    pose.global = Similarity::from_yaw(
        t.at("scale").get<double>(), t.at("yaw_deg").get<double>(),
        Vec3(t.at("translation")[0].get<double>(), t.at("translation")[1].get<double>(),
             t.at("translation")[2].get<double>()));
    const SkinningData data = prepare_skinning(asset);
    const std::vector<Vec3> V = skin_asset(asset, data, topological_order(asset), state, pose);
    Eigen::AlignedBox3d box;
    box.setEmpty();
    for (const Vec3& v : V) box.extend(v);
    SdfOptions o;
    o.resolution = 64;
    o.around = box.center();
    o.radius = 0.5 * box.diagonal().norm() + 0.2;
    const SceneSdf sdf = build_scene_sdf(scenes[scene], o);
    // Meshes resting exactly on a surface sit within float rounding of psi = 0 (a few
    // resting ones 0.1-0.6 mm above it): 1 mm tolerance for contact and collision.
    MetricOptions tolerance;
    tolerance.tolerance = 1e-3;
    const PhysicalMetrics m = physical_metrics(sdf, V, tolerance);
    const PhysicalMetrics strict = physical_metrics(sdf, V);
    all.push_back(m);
    std::size_t brute_inside = 0, grid_inside = 0;
    for (const Vec3& v : V)
      if (sdf.sample(v) < -1e-3) {
        ++grid_inside;
        const test::BruteSample r = test::brute_force(scenes[scene], v);
        brute_inside += r.sign < 0 && r.distance > 1e-3;
      }
    std::printf(
        "%-24s tolerance 0: non-collision %.4f contact %.0f | brute force inside %zu of %zu\n",
        id.c_str(), strict.non_collision, strict.contact, brute_inside, grid_inside);
    double lowest = 1e300, lowest_y = 1e300;
    for (const Vec3& v : V) {
      lowest = std::min(lowest, sdf.sample(v));
      lowest_y = std::min(lowest_y, v.y());
    }
    std::printf("%-24s non-collision %.4f contact %.0f  min psi %.5f  min y %.5f\n", id.c_str(),
                m.non_collision, m.contact, lowest, lowest_y);
    if (m.non_collision < 0.99) {
      // Check against exact distance with the rule's sign: is the pose itself sunk?
      std::size_t free = 0;
      for (const Vec3& v : V) {
        const test::BruteSample r = test::brute_force(scenes[scene], v);
        free += !(r.sign < 0 && r.distance > tolerance.tolerance);
      }
      const double exact = static_cast<double>(free) / static_cast<double>(V.size());
      std::printf("%-24s exact (brute-force) non-collision %.4f\n", id.c_str(), exact);
      EXPECT_NEAR(m.non_collision, exact, 0.01) << id;
      EXPECT_LT(exact, 0.99) << id << ": the grid reports collision the exact field does not";
    }
    const bool airborne = id == "shiba_fence_jump" || id == "dragon_meadow_hover";
    EXPECT_EQ(m.contact, airborne ? 0.0 : 1.0) << id;
  }
  const PhysicalMetrics mean = mean_metrics(all);
  std::printf("mean non-collision %.4f contact %.3f over %zu cases\n", mean.non_collision,
              mean.contact, all.size());
}

}  // namespace
}  // namespace a3syn
