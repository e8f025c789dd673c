// Scene SDF builds and samples. living_room.glb runs only when the shared data is there.
#include <benchmark/benchmark.h>

#include <filesystem>
#include <random>

#include "a3syn/core/random_vec.h"
#include "a3syn/scene/scene_mesh.h"
#include "a3syn/scene/scene_sdf.h"

namespace {

// A ground slab with a few boxes on it (closed parts, 12 triangles each).
a3syn::TriangleMesh boxes_scene() {
  a3syn::TriangleMesh m;
  auto box = [&m](const a3syn::Vec3& lo, const a3syn::Vec3& hi) {
    const int v0 = static_cast<int>(m.vertices.size());
    for (int i = 0; i < 8; ++i)
      m.vertices.emplace_back((i & 1) ? hi.x() : lo.x(), (i & 2) ? hi.y() : lo.y(),
                              (i & 4) ? hi.z() : lo.z());
    const int q[6][4] = {{0, 4, 6, 2}, {1, 3, 7, 5}, {0, 1, 5, 4},
                         {2, 6, 7, 3}, {0, 2, 3, 1}, {4, 5, 7, 6}};
    for (const auto& f : q) {
      m.triangles.emplace_back(v0 + f[0], v0 + f[1], v0 + f[2]);
      m.triangles.emplace_back(v0 + f[0], v0 + f[2], v0 + f[3]);
    }
  };
  box(a3syn::Vec3(-5, -0.2, -5), a3syn::Vec3(5, 0, 5));
  for (int i = 0; i < 4; ++i)
    box(a3syn::Vec3(0.3 * i, 0, -0.5), a3syn::Vec3(0.3 * i + 0.3, 0.17 * (i + 1), 0.5));
  m.triangle_material.assign(m.triangles.size(), -1);
  return m;
}

const a3syn::TriangleMesh* living_room() {
  static const a3syn::TriangleMesh* mesh = [] {
    const std::filesystem::path p =
        std::filesystem::path(A3SYN_SHARED_DIR) / "assets" / "scenes" / "living_room.glb";
    return std::filesystem::exists(p) ? new a3syn::TriangleMesh(a3syn::load_scene_mesh(p))
                                      : nullptr;
  }();
  return mesh;
}

void BM_SdfLivingRoom(benchmark::State& state) {
  const a3syn::TriangleMesh* mesh = living_room();
  if (!mesh) {
    state.SkipWithError("shared living_room.glb not found");
    return;
  }
  a3syn::SdfOptions o;
  o.resolution = static_cast<int>(state.range(0));
  for (auto _ : state) benchmark::DoNotOptimize(a3syn::build_scene_sdf(*mesh, o).values().data());
  state.counters["triangles"] = static_cast<double>(mesh->triangle_count());
}
BENCHMARK(BM_SdfLivingRoom)->Arg(128)->Arg(256)->Unit(benchmark::kMillisecond)->UseRealTime();

// The grids the two husky cases of shared/benchmark/cases.json build (a cube of half side
// two bounding radii around the placed dog, 128 samples a side): most of the case's SDF time.
void BM_SdfLivingRoomCase(benchmark::State& state) {
  const a3syn::TriangleMesh* mesh = living_room();
  if (!mesh) {
    state.SkipWithError("shared living_room.glb not found");
    return;
  }
  a3syn::SdfOptions o;
  if (state.range(0) == 0) {  // husky_room_table: on the table
    o.around = a3syn::Vec3(0.0, 1.2513, -0.2);
    o.radius = 1.2581;
  } else {  // husky_room_floor_lie: on the floor
    o.around = a3syn::Vec3(1.5, 0.4513, -1.5);
    o.radius = 1.2758;
  }
  for (auto _ : state) benchmark::DoNotOptimize(a3syn::build_scene_sdf(*mesh, o).values().data());
}
BENCHMARK(BM_SdfLivingRoomCase)
    ->ArgName("floor")
    ->Arg(0)
    ->Arg(1)
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();

// What the pipeline computes of those grids before its stages: a lazy grid and the bricks of
// the rest pose's bounding ball (radius half the cube's half side).
void BM_SdfLivingRoomCaseLazyBall(benchmark::State& state) {
  const a3syn::TriangleMesh* mesh = living_room();
  if (!mesh) {
    state.SkipWithError("shared living_room.glb not found");
    return;
  }
  a3syn::SdfOptions o;
  o.lazy = true;
  if (state.range(0) == 0) {
    o.around = a3syn::Vec3(0.0, 1.2513, -0.2);
    o.radius = 1.2581;
  } else {
    o.around = a3syn::Vec3(1.5, 0.4513, -1.5);
    o.radius = 1.2758;
  }
  std::size_t bricks = 0;
  for (auto _ : state) {
    const a3syn::SceneSdf sdf = a3syn::build_scene_sdf(*mesh, o);
    sdf.compute_ball(*o.around, 0.5 * o.radius);
    bricks = sdf.computed_bricks();
    benchmark::DoNotOptimize(sdf.sample(*o.around));
  }
  state.counters["bricks"] = static_cast<double>(bricks);
}
BENCHMARK(BM_SdfLivingRoomCaseLazyBall)
    ->ArgName("floor")
    ->Arg(0)
    ->Arg(1)
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();

void BM_SdfLoadLivingRoom(benchmark::State& state) {
  const std::filesystem::path p =
      std::filesystem::path(A3SYN_SHARED_DIR) / "assets" / "scenes" / "living_room.glb";
  if (!std::filesystem::exists(p)) {
    state.SkipWithError("shared living_room.glb not found");
    return;
  }
  for (auto _ : state) benchmark::DoNotOptimize(a3syn::load_scene_mesh(p).triangles.data());
}
BENCHMARK(BM_SdfLoadLivingRoom)->Unit(benchmark::kMillisecond)->UseRealTime();

void BM_SdfBoxes(benchmark::State& state) {
  const a3syn::TriangleMesh mesh = boxes_scene();
  a3syn::SdfOptions o;
  o.resolution = static_cast<int>(state.range(0));
  for (auto _ : state) benchmark::DoNotOptimize(a3syn::build_scene_sdf(mesh, o).values().data());
}
BENCHMARK(BM_SdfBoxes)->Arg(64)->Arg(128)->Unit(benchmark::kMillisecond)->UseRealTime();

// Trilinear value + gradient at random points (the optimiser's SDF loss reads these). Arg 0:
// over the whole box; 1: over a quarter of it; 2: the same from a lazy grid of which only the
// bricks those points read are computed (the cost of the check per sample that they are).
void BM_SdfSample(benchmark::State& state) {
  const a3syn::TriangleMesh mesh = boxes_scene();
  a3syn::SdfOptions o;
  o.resolution = 64;
  o.lazy = state.range(0) == 2;
  const a3syn::SceneSdf sdf = a3syn::build_scene_sdf(mesh, o);
  std::mt19937 rng(1);
  std::uniform_real_distribution<double> u(0, 1);
  std::vector<a3syn::Vec3> points(4096);
  const a3syn::Vec3 lo = sdf.grid().origin, span = sdf.grid().max_corner() - lo;
  const double part = state.range(0) == 0 ? 1.0 : 0.25;  // a lazy grid stays incomplete
  for (auto& p : points) p = lo + part * span.cwiseProduct(a3syn::random_vec3(u, rng));
  for (const auto& p : points) benchmark::DoNotOptimize(sdf.sample(p));
  for (auto _ : state) {
    double sum = 0;
    a3syn::Vec3 g;
    for (const auto& p : points) sum += sdf.sample(p, g) + g.x();
    benchmark::DoNotOptimize(sum);
  }
  state.SetItemsProcessed(state.iterations() * static_cast<std::int64_t>(points.size()));
}
BENCHMARK(BM_SdfSample)->ArgName("points")->Arg(0)->Arg(1)->Arg(2);

}  // namespace

BENCHMARK_MAIN();
