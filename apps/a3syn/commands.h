#pragma once
// Each subcommand lives in its own file and registers itself on the root app. No logic here
// beyond argument plumbing: the work is in the libraries.
#include <CLI/CLI.hpp>

namespace a3syn::cli {

//! Flags every subcommand shares.
struct CommonFlags {
  bool quiet = false;
  int verbose = 0;
};
CommonFlags& common_flags();

void register_inspect(CLI::App& app);
void register_check(CLI::App& app);
void register_skin(CLI::App& app);
void register_convert(CLI::App& app);
void register_demo(CLI::App& app);
void register_sdf(CLI::App& app);
void register_render(CLI::App& app);
void register_fit(CLI::App& app);
void register_backends(CLI::App& app);
void register_pose(CLI::App& app);
void register_apply(CLI::App& app);
//! `bench` and its `speed` group; the per-topic benches register under `speed`.
void register_bench(CLI::App& app);
void register_bench_speed_sdf(CLI::App& speed);
void register_bench_speed_raster(CLI::App& speed);
void register_bench_speed_fit(CLI::App& speed);
void register_bench_speed_case(CLI::App& speed);

}  // namespace a3syn::cli
