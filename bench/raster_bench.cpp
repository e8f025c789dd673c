// Rasterizer benchmarks. The shared ones (living_room.glb + ShibaInu.glb, the speed
// anchor) skip with the reason when ../shared (or $A3SYN_SHARED) is absent; the procedural
// ones always run. Run with --benchmark_repetitions=5 and read the medians (real_time: the
// work is spread over all cores).
#include <benchmark/benchmark.h>

#include <cstdlib>
#include <filesystem>
#include <memory>

#include "a3syn/asset/load.h"
#include "a3syn/core/parallel.h"
#include "a3syn/examples/example_scene.h"
#include "a3syn/render/camera_ring.h"
#include "a3syn/render/mask.h"
#include "a3syn/render/rasterizer.h"
#include "a3syn/render/shading.h"
#include "a3syn/rig/forward_kinematics.h"
#include "a3syn/rig/lbs.h"
#include "a3syn/rig/posed_asset.h"
#include "a3syn/scene/scene_mesh.h"

namespace {

using namespace a3syn;

std::filesystem::path shared_path(const char* rel) {
  const char* env = std::getenv("A3SYN_SHARED");
  return std::filesystem::path(env ? env : A3SYN_SHARED_DIR) / rel;
}

struct Setup {
  TriangleMesh object, scene;
  std::vector<Camera> cameras;
};

std::vector<Camera> ring_cameras(const TriangleMesh& object, int size) {
  RingOptions ring;
  ring.width = ring.height = size;
  std::vector<Camera> cams;
  for (const RingView& v : camera_ring(bounding_sphere(object.vertices), ring))
    cams.push_back(v.camera);
  return cams;
}

// The anchor: ShibaInu (rest pose, scale 0.2026 as in the cases) on the living
// room's floor, where the husky lies in case husky_room_floor_lie.
const Setup* living_room() {
  static std::unique_ptr<Setup> s = []() -> std::unique_ptr<Setup> {
    const auto obj = shared_path("assets/rigs/ShibaInu.glb"),
               scn = shared_path("assets/scenes/living_room.glb");
    if (!std::filesystem::exists(obj) || !std::filesystem::exists(scn)) return nullptr;
    auto out = std::make_unique<Setup>();
    const RiggedAsset asset = load_asset(obj);
    const SkinningData data = prepare_skinning(asset);
    Pose pose;
    pose.global = Similarity::from_yaw(0.202611, 0, Vec3(1.5, 0, -1.633));
    out->object = posed_triangle_mesh(
        asset, data, skin_asset(asset, data, topological_order(asset), rest_state(asset), pose));
    out->scene = load_scene_mesh(scn);
    out->cameras = ring_cameras(out->object, 512);
    return out;
  }();
  return s.get();
}

// About as many triangles as the anchor, made in code: a sphere in a room of boxes.
const Setup* procedural() {
  static std::unique_ptr<Setup> s = [] {
    auto out = std::make_unique<Setup>();
    auto box = [](TriangleMesh& m, const Vec3& lo, const Vec3& hi) {
      append_mesh(m, make_box(lo, hi, Vec4::Ones()));
    };
    box(out->scene, Vec3(-5, -0.1, -5), Vec3(5, 0, 5));
    for (int i = 0; i < 1580; ++i) {  // 1580 boxes = 18960 triangles of furniture-like clutter
      const double x = -4.5 + 9.0 * ((i * 37) % 97) / 97.0, z = -4.5 + 9.0 * ((i * 61) % 89) / 89.0;
      const double h = 0.1 + 0.9 * ((i * 13) % 29) / 29.0;
      box(out->scene, Vec3(x, 0, z), Vec3(x + 0.15, h, z + 0.15));
    }
    const int rings = 30, segs = 33;  // sphere object, about 2k triangles
    for (int i = 0; i <= rings; ++i)
      for (int j = 0; j < segs; ++j) {
        const double th = 3.14159265 * i / rings, ph = 2 * 3.14159265 * j / segs;
        out->object.vertices.emplace_back(0.3 * std::sin(th) * std::cos(ph),
                                          0.35 + 0.3 * std::cos(th),
                                          0.3 * std::sin(th) * std::sin(ph));
      }
    for (int i = 0; i < rings; ++i)
      for (int j = 0; j < segs; ++j) {
        const int a = i * segs + j, b = i * segs + (j + 1) % segs;
        out->object.triangles.emplace_back(a, b, b + segs);
        out->object.triangles.emplace_back(a, b + segs, a + segs);
      }
    out->object.triangle_material.assign(out->object.triangles.size(), -1);
    out->scene.triangle_material.assign(out->scene.triangles.size(), -1);
    out->cameras = ring_cameras(out->object, 512);
    return out;
  }();
  return s.get();
}

void ring(benchmark::State& state, const Setup* s, bool rgb) {
  if (!s) {
    state.SkipWithError("shared living_room.glb / ShibaInu.glb not found (set A3SYN_SHARED)");
    return;
  }
  const std::vector<const TriangleMesh*> meshes{&s->object, &s->scene};
  for (auto _ : state) {
    parallel_for(s->cameras.size(), [&](std::size_t b, std::size_t e) {
      for (std::size_t v = b; v < e; ++v) {
        const RasterBuffers buf = rasterize(meshes, s->cameras[v]);
        benchmark::DoNotOptimize(buf.depth.data());
        if (rgb) {
          const Image img =
              encode_srgb_image(shade_linear(buf, meshes, s->cameras[v]), buf.width, buf.height);
          benchmark::DoNotOptimize(img.data.data());
        }
      }
    });
  }
  state.counters["views"] = static_cast<double>(s->cameras.size());
  state.counters["triangles"] =
      static_cast<double>(s->object.triangle_count() + s->scene.triangle_count());
}

void BM_LivingRoomRing100IdsDepth(benchmark::State& st) { ring(st, living_room(), false); }
void BM_LivingRoomRing100Rgb(benchmark::State& st) { ring(st, living_room(), true); }
void BM_ProceduralRing100IdsDepth(benchmark::State& st) { ring(st, procedural(), false); }

void BM_LivingRoomOneView(benchmark::State& state) {
  const Setup* s = living_room();
  if (!s) {
    state.SkipWithError("shared living_room.glb / ShibaInu.glb not found (set A3SYN_SHARED)");
    return;
  }
  for (auto _ : state)
    benchmark::DoNotOptimize(rasterize({&s->object, &s->scene}, s->cameras[27]).depth.data());
}

void BM_Dilate512(benchmark::State& state) {
  Image m(512, 512, 1);
  for (int y = 200; y < 320; ++y)
    for (int x = 180; x < 330; ++x) m.at(x, y) = 255;
  for (auto _ : state)
    benchmark::DoNotOptimize(dilate_mask(m, default_dilation_radius(512, 512)).data.data());
}

BENCHMARK(BM_LivingRoomRing100IdsDepth)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_LivingRoomRing100Rgb)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_ProceduralRing100IdsDepth)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_LivingRoomOneView)->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK(BM_Dilate512)->Unit(benchmark::kMillisecond)->UseRealTime();

}  // namespace

BENCHMARK_MAIN();
