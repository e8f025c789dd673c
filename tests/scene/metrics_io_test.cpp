#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <random>

#include "a3syn/core/errors.h"
#include "a3syn/core/file_io.h"
#include "a3syn/core/random_vec.h"
#include "a3syn/scene/bvh.h"
#include "a3syn/scene/metrics.h"
#include "a3syn/scene/scene_mesh.h"
#include "a3syn/scene/scene_sdf.h"
#include "a3syn/scene/sdf_io.h"
#include "fixtures.h"
#include "support/shared_data.h"

namespace a3syn {
namespace {

// Uniform samples on the surface of the axis-aligned cube [lo, lo + size]^3, n x n per face.
std::vector<Vec3> cube_surface_samples(const Vec3& lo, double size, int n) {
  std::vector<Vec3> out;
  for (int axis = 0; axis < 3; ++axis)
    for (int side = 0; side < 2; ++side)
      for (int a = 0; a < n; ++a)
        for (int b = 0; b < n; ++b) {
          Vec3 p;
          p[axis] = side * size;
          p[(axis + 1) % 3] = (a + 0.5) / n * size;
          p[(axis + 2) % 3] = (b + 0.5) / n * size;
          out.push_back(lo + p);
        }
  return out;
}

// Around the cube, so every sample lies inside the grid (beyond it the field is the border
// value plus the distance to the box, which rises again below a one-sided plane).
SceneSdf ground_sdf() {
  SdfOptions o;
  o.resolution = 64;
  o.around = Vec3(0, 0, 0);
  o.radius = 1.5;
  return build_scene_sdf(test::plane_mesh(3.0, 0.0, 4), o);
}

TEST(SceneMetrics, CubeRestingOnAPlane) {
  const SceneSdf sdf = ground_sdf();
  const PhysicalMetrics m =
      physical_metrics(sdf, cube_surface_samples(Vec3(-0.5, 0, -0.5), 1.0, 20));
  EXPECT_EQ(m.non_collision, 1.0);
  EXPECT_EQ(m.contact, 1.0);
}

TEST(SceneMetrics, CubeSunkHalfway) {
  const SceneSdf sdf = ground_sdf();
  const PhysicalMetrics m =
      physical_metrics(sdf, cube_surface_samples(Vec3(-0.5, -0.5, -0.5), 1.0, 20));
  // Bottom face and half of each side are below: 3 of 6 faces' area.
  EXPECT_NEAR(m.non_collision, 0.5, 0.01);
  EXPECT_EQ(m.contact, 1.0);
}

TEST(SceneMetrics, CubeFloatingAndTolerance) {
  const SceneSdf sdf = ground_sdf();
  const std::vector<Vec3> V = cube_surface_samples(Vec3(-0.5, 0.01, -0.5), 1.0, 10);
  EXPECT_EQ(physical_metrics(sdf, V).contact, 0.0);
  EXPECT_EQ(physical_metrics(sdf, V).non_collision, 1.0);
  MetricOptions tol;
  tol.tolerance = 0.02;
  EXPECT_EQ(physical_metrics(sdf, V, tol).contact, 1.0);
  // A shallow sink within the tolerance does not count as collision.
  const std::vector<Vec3> sunk = cube_surface_samples(Vec3(-0.5, -0.01, -0.5), 1.0, 10);
  EXPECT_LT(physical_metrics(sdf, sunk).non_collision, 1.0);
  EXPECT_EQ(physical_metrics(sdf, sunk, tol).non_collision, 1.0);
}

TEST(SceneMetrics, BatchMeans) {
  const PhysicalMetrics m = mean_metrics({{1.0, 1.0}, {0.5, 0.0}, {0.9, 1.0}});
  EXPECT_NEAR(m.non_collision, 0.8, 1e-12);
  EXPECT_NEAR(m.contact, 2.0 / 3.0, 1e-12);
  EXPECT_THROW(physical_metrics(std::vector<double>{}), InvalidInput);
}

TEST(SceneSdfIo, RoundTrip) {
  const SceneSdf sdf = ground_sdf();
  const auto path = test::binary_dir() / "scene_test_out" / "ground.sdf";
  std::filesystem::remove(path);
  save_scene_sdf(path, sdf, "plane");
  const SceneSdf back = load_scene_sdf(path);
  EXPECT_EQ(back.grid().dims, sdf.grid().dims);
  EXPECT_EQ(back.grid().origin, sdf.grid().origin);
  EXPECT_EQ(back.grid().voxel, sdf.grid().voxel);
  EXPECT_EQ(back.values(), sdf.values());
}

TEST(SceneSdfIo, BadFilesNameTheFile) {
  const auto dir = test::binary_dir() / "scene_test_out";
  std::filesystem::create_directories(dir);
  auto expect_error = [](const std::filesystem::path& p) {
    try {
      load_scene_sdf(p);
      ADD_FAILURE() << p << " loaded";
    } catch (const std::exception& e) {
      EXPECT_NE(std::string(e.what()).find(p.filename().string()), std::string::npos) << e.what();
    }
  };
  expect_error(dir / "missing.sdf");
  write_file_atomic(dir / "foreign.sdf", std::string("hello world, not a grid"));
  expect_error(dir / "foreign.sdf");
  const SceneSdf sdf = ground_sdf();
  save_scene_sdf(dir / "whole.sdf", sdf);
  std::vector<std::uint8_t> bytes = read_file_bytes(dir / "whole.sdf");
  bytes.resize(bytes.size() - 7);
  write_file_atomic(dir / "truncated.sdf", bytes.data(), bytes.size());
  expect_error(dir / "truncated.sdf");
}

TEST(SceneMesh, CleanRemovesDegenerateAndRejectsNaN) {
  TriangleMesh m = test::box_mesh(Vec3(0, 0, 0), Vec3(1, 1, 1));
  m.vertices.emplace_back(2, 2, 2);
  m.triangles.emplace_back(0, 0, 1);                                        // repeated corner
  m.triangles.emplace_back(0, 7, static_cast<int>(m.vertices.size()) - 1);  // collinear
  m.triangle_material.resize(m.triangles.size(), -1);
  EXPECT_EQ(clean_scene_mesh(m, "test"), 2u);
  EXPECT_EQ(m.triangles.size(), 12u);
  EXPECT_EQ(m.triangle_material.size(), 12u);
  TriangleMesh nan = test::box_mesh(Vec3(0, 0, 0), Vec3(1, 1, 1));
  nan.vertices[2].y() = std::nan("");
  try {
    clean_scene_mesh(nan, "scene.glb");
    FAIL();
  } catch (const InvalidInput& e) {
    EXPECT_NE(std::string(e.what()).find("scene.glb"), std::string::npos);
    EXPECT_NE(std::string(e.what()).find("not finite"), std::string::npos);
  }
  TriangleMesh empty;
  EXPECT_THROW(clean_scene_mesh(empty, "x"), InvalidInput);
  TriangleMesh lines;
  lines.vertices = {Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(2, 0, 0)};
  lines.triangles = {Vec3i(0, 1, 2)};
  EXPECT_THROW(clean_scene_mesh(lines, "x"), InvalidInput);
}

TEST(SceneBvh, QueriesMatchBruteForce) {
  TriangleMesh m = test::box_mesh(Vec3(-1, -1, -1), Vec3(1, 1, 1));
  append_mesh(m, test::plane_mesh(3.0, -1.5, 6));
  const TriangleBvh bvh(m.vertices, m.triangles, 2);
  std::mt19937 rng(9);
  std::uniform_real_distribution<double> u(-3, 3);
  for (int s = 0; s < 300; ++s) {
    const Vec3 p = random_vec3(u, rng);
    const test::BruteSample r = test::brute_force(m, p);
    const TriangleBvh::ClosestHit hit = bvh.closest_point(p);
    EXPECT_NEAR(hit.distance, r.distance, 1e-12);
    EXPECT_NEAR((hit.point - p).norm(), r.distance, 1e-12);
    EXPECT_NEAR(bvh.winding_number(p, 2.0), r.winding, test::kWindingTolerance);
    // beta huge: every triangle summed exactly, up to the polynomial atan2 (1e-5 rad each).
    EXPECT_NEAR(bvh.winding_number(p, 1e9), r.winding, 2e-4);
    // Ray towards a random direction: first hit equals the brute-force first hit.
    const Vec3 dir = random_vec3(u, rng).normalized();
    double best = -1;
    for (const Vec3i& f : m.triangles) {
      const double t = ray_triangle(p, dir, m.vertices[static_cast<std::size_t>(f[0])],
                                    m.vertices[static_cast<std::size_t>(f[1])],
                                    m.vertices[static_cast<std::size_t>(f[2])], 0, 1e30);
      if (t >= 0 && (best < 0 || t < best)) best = t;
    }
    EXPECT_NEAR(bvh.intersect_ray(p, dir).t, best, 1e-9);
    std::vector<int> near;
    bvh.triangles_within(p, r.distance + 0.5, near);
    std::size_t expected = 0;
    for (const Vec3i& f : m.triangles)
      expected += closest_point_on_triangle(p, m.vertices[static_cast<std::size_t>(f[0])],
                                            m.vertices[static_cast<std::size_t>(f[1])],
                                            m.vertices[static_cast<std::size_t>(f[2])]) <=
                  (r.distance + 0.5) * (r.distance + 0.5);
    EXPECT_EQ(near.size(), expected);
  }
}

// OBJ goes through assimp: a unit cube of quads, negative inside.
TEST(SceneMesh, LoadsObjThroughAssimp) {
  const auto path = test::binary_dir() / "scene_test_out" / "cube.obj";
  write_file_atomic(path, std::string("v -1 -1 -1\nv 1 -1 -1\nv -1 1 -1\nv 1 1 -1\nv -1 -1 1\n"
                                      "v 1 -1 1\nv -1 1 1\nv 1 1 1\nf 1 5 7 3\nf 2 4 8 6\n"
                                      "f 1 2 6 5\nf 3 7 8 4\nf 1 3 4 2\nf 5 6 8 7\n"));
  const TriangleMesh m = load_scene_mesh(path);
  ASSERT_EQ(m.triangle_count(), 12u);
  SdfOptions o;
  o.resolution = 33;
  const SceneSdf sdf = build_scene_sdf(m, o);
  EXPECT_LT(sdf.sample(Vec3(0, 0, 0)), -0.9);
  EXPECT_NEAR(sdf.sample(Vec3(0.2, 1.5, 0.1)), 0.5, 1e-6);
}

TEST(SceneMesh, LoadsSharedSceneInWorldSpace) {
  A3SYN_REQUIRE_SHARED();
  std::vector<std::string> warnings;
  const TriangleMesh m =
      load_scene_mesh(test::shared_dir() / "assets" / "scenes" / "living_room.glb", &warnings);
  EXPECT_EQ(m.triangle_count(), 18993u);
  EXPECT_EQ(m.triangle_material.size(), m.triangle_count());
}

}  // namespace
}  // namespace a3syn
