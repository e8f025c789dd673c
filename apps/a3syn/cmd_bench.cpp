#include "commands.h"

namespace a3syn::cli {

void register_bench(CLI::App& app) {
  CLI::App* bench = app.add_subcommand("bench", "benchmarks of a3syn's stages");
  bench->require_subcommand(1);
  CLI::App* speed = bench->add_subcommand(
      "speed", "time one stage; the last line is 'seconds X' or 'ms_per_iteration X'");
  speed->require_subcommand(1);
  register_bench_speed_sdf(*speed);
  register_bench_speed_raster(*speed);
  register_bench_speed_fit(*speed);
}

}  // namespace a3syn::cli
