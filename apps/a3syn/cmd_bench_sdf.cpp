// a3syn bench speed sdf --scene SCENE --resolution N: times building the grid (loading
// excluded); the last line is "seconds X".
#include <chrono>
#include <cstdio>

#include "a3syn/scene/scene_mesh.h"
#include "a3syn/scene/scene_sdf.h"
#include "commands.h"

namespace a3syn::cli {

void register_bench_speed_sdf(CLI::App& speed) {
  struct Args {
    std::string scene;
    int resolution = 128;
    int repeat = 1;
  };
  auto args = std::make_shared<Args>();
  CLI::App* cmd = speed.add_subcommand("sdf", "time building the scene SDF grid");
  cmd->add_option("--scene", args->scene, "scene file")->required();
  cmd->add_option("--resolution", args->resolution, "samples along the longest side")->capture_default_str();
  cmd->add_option("--repeat", args->repeat, "builds to time; the best is reported")->capture_default_str();
  cmd->callback([args]() {
    const TriangleMesh mesh = load_scene_mesh(args->scene);
    SdfOptions options;
    options.resolution = args->resolution;
    double best = 1e300;
    for (int r = 0; r < std::max(1, args->repeat); ++r) {
      const auto t0 = std::chrono::steady_clock::now();
      const SceneSdf sdf = build_scene_sdf(mesh, options);
      const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
      best = std::min(best, s);
      if (!common_flags().quiet)
        std::printf("build %d: %.4f s, grid %d x %d x %d, %zu triangles\n", r, s,
                    sdf.grid().dims[0], sdf.grid().dims[1], sdf.grid().dims[2], mesh.triangle_count());
    }
    std::printf("seconds %.6f\n", best);
  });
}

}  // namespace a3syn::cli
