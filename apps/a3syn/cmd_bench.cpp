#include "commands.h"

namespace a3syn::cli {

// cmd_bench_cases.cpp: `bench cases`, `bench merge`, `bench table` (issue 12). Declared here, not
// in commands.h, because only this file registers them.
void register_bench_cases(CLI::App& bench);

void register_bench(CLI::App& app) {
  CLI::App* bench = app.add_subcommand("bench", "benchmarks of a3syn's stages");
  bench->require_subcommand(1);
  CLI::App* speed = bench->add_subcommand(
      "speed", "time one stage; the last line is 'seconds X' or 'ms_per_iteration X'");
  speed->require_subcommand(1);
  register_bench_speed_sdf(*speed);
  register_bench_speed_raster(*speed);
  register_bench_speed_fit(*speed);
  register_bench_speed_case(*speed);
  register_bench_cases(*bench);
}

}  // namespace a3syn::cli
