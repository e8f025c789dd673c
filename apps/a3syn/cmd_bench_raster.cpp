// a3syn bench speed raster: N ring views of an object placed in a scene, ids and depth
// (optionally RGB too); the last line is `seconds X` (the best of --repeat runs).
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <ctime>
#include <memory>

#include "a3syn/core/errors.h"
#include "a3syn/core/parallel.h"
#include "a3syn/render/camera_ring.h"
#include "a3syn/render/rasterizer.h"
#include "a3syn/render/shading.h"
#include "commands.h"
#include "render_inputs.h"

namespace a3syn::cli {
namespace {

struct BenchArgs {
  std::string scene, object;
  int views = 100, size = 512, repeat = 3;
  bool rgb = false;
  double scale = 1, yaw = 0;
  std::vector<double> at{0, 0, 0};
};

void run(const BenchArgs& a) {
  if (a.views <= 0) throw InvalidInput("--views must be positive");
  if (a.size <= 0)
    throw InvalidInput("--image-size must be positive, got " + std::to_string(a.size));
  if (a.repeat <= 0) throw InvalidInput("--repeat must be positive");
  if (a.at.size() != 3) throw InvalidInput("--at needs x y z");
  ObjectPlacement p;
  p.placement = Similarity::from_yaw(a.scale, a.yaw, Vec3(a.at[0], a.at[1], a.at[2]));
  const TriangleMesh object = posed_object_mesh(a.object, p);
  const TriangleMesh scene = load_scene(a.scene);
  RingOptions ring;
  ring.width = ring.height = a.size;
  // N views: the standard rings, repeated with shifted azimuths when N > 100.
  std::vector<Camera> cams;
  const BoundingSphere sphere = bounding_sphere(object.vertices);
  for (int round = 0; static_cast<int>(cams.size()) < a.views; ++round) {
    ring.azimuth_start_deg = 7.0 * round;
    for (const RingView& v : camera_ring(sphere, ring))
      if (static_cast<int>(cams.size()) < a.views) cams.push_back(v.camera);
  }
  const std::vector<const TriangleMesh*> meshes{&object, &scene};
  std::vector<long long> hits(cams.size());
  double best = 1e30, best_cpu = 1e30;
  auto cpu_now = [] {
    timespec ts{};
    clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts);
    return ts.tv_sec + 1e-9 * ts.tv_nsec;
  };
  for (int r = 0; r < a.repeat; ++r) {
    const double c0 = cpu_now();
    const auto t0 = std::chrono::steady_clock::now();
    parallel_for(cams.size(), [&](std::size_t b, std::size_t e) {
      for (std::size_t v = b; v < e; ++v) {
        const RasterBuffers buf = rasterize(meshes, cams[v]);
        long long n = 0;
        for (int m : buf.mesh_id) n += m >= 0;
        if (a.rgb) {
          const Image img = encode_srgb_image(shade_linear(buf, meshes, cams[v]), a.size, a.size);
          n += img.data[0];
        }
        hits[v] = n;
      }
    });
    best = std::min(best,
                    std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
    best_cpu = std::min(best_cpu, cpu_now() - c0);
  }
  long long total = 0;
  for (long long h : hits) total += h;
  if (!common_flags().quiet) {
    std::printf("triangles %zu (object %zu, scene %zu)\n",
                object.triangle_count() + scene.triangle_count(), object.triangle_count(),
                scene.triangle_count());
    std::printf("views %d size %d layers %s threads %d repeat %d\n", a.views, a.size,
                a.rgb ? "ids+depth+rgb" : "ids+depth", hardware_threads(), a.repeat);
    std::printf("covered pixels per view %.0f\n", static_cast<double>(total) / cams.size());
    // CPU time summed over threads: on a busy machine, cpu / threads estimates the wall time
    // the run would take with the cores to itself.
    std::printf("cpu_seconds %.4f\n", best_cpu);
  }
  std::printf("seconds %.4f\n", best);
}

}  // namespace

void register_bench_speed_raster(CLI::App& speed) {
  auto args = std::make_shared<BenchArgs>();
  CLI::App* cmd =
      speed.add_subcommand("raster", "time N ring views of an object in a scene (ids and depth)");
  cmd->add_option("--scene", args->scene, "scene mesh file")->required();
  cmd->add_option("--object", args->object, "rigged object, rest pose")->required();
  cmd->add_option("--views", args->views, "number of views")->capture_default_str();
  cmd->add_option("--image-size", args->size, "image side in pixels")->capture_default_str();
  cmd->add_option("--repeat", args->repeat, "runs; the best is reported")->capture_default_str();
  cmd->add_flag("--rgb", args->rgb, "shade RGB too");
  cmd->add_option("--scale", args->scale, "object scale")->capture_default_str();
  cmd->add_option("--yaw", args->yaw, "object yaw, degrees")->capture_default_str();
  cmd->add_option("--at", args->at, "object translation x y z")->expected(3);
  cmd->callback([args] { run(*args); });
}

}  // namespace a3syn::cli
