// Micro-benchmarks of one fitting step (the speed case) and its parts, on the shared
// ShibaInu and Horse when ../shared is there, else on nothing (the benchmarks skip).
#include <benchmark/benchmark.h>

#include <cstdlib>
#include <filesystem>
#include <memory>

#include "a3syn/asset/load.h"
#include "a3syn/bench/step_benchmark.h"

namespace {

std::filesystem::path shared_rig(const char* name) {
  const char* env = std::getenv("A3SYN_SHARED");
  const std::filesystem::path root = env ? env : A3SYN_SHARED_DIR;
  return root / "assets" / "rigs" / name;
}

void fit_step(benchmark::State& state, const char* asset_name, bool translate) {
  const auto path = shared_rig(asset_name);
  if (!std::filesystem::exists(path)) {
    state.SkipWithError("shared asset not found (set A3SYN_SHARED)");
    return;
  }
  const a3syn::RiggedAsset asset = a3syn::load_asset(path);
  a3syn::DegreesOfFreedomOptions dof;
  dof.translate = translate;
  a3syn::StepBenchmark bench(asset, 0.5, 64, dof);
  for (int i = 0; i < 20; ++i) bench.step();
  for (auto _ : state) benchmark::DoNotOptimize(bench.step());
  state.counters["vertices"] = bench.vertex_count();
  state.counters["bones"] = bench.bone_count();
  state.counters["translated"] = bench.translated_count();
}

// With the translations the rig's clips use (the default fit), and rotations only (the paper's).
void BM_FitStepShibaInu(benchmark::State& state) { fit_step(state, "ShibaInu.glb", true); }
void BM_FitStepHorse(benchmark::State& state) { fit_step(state, "Horse.glb", true); }
void BM_FitStepShibaInuRotationsOnly(benchmark::State& state) {
  fit_step(state, "ShibaInu.glb", false);
}
void BM_FitStepHorseRotationsOnly(benchmark::State& state) { fit_step(state, "Horse.glb", false); }
BENCHMARK(BM_FitStepShibaInu)->Unit(benchmark::kMicrosecond)->MeasureProcessCPUTime();
BENCHMARK(BM_FitStepHorse)->Unit(benchmark::kMicrosecond)->MeasureProcessCPUTime();
BENCHMARK(BM_FitStepShibaInuRotationsOnly)->Unit(benchmark::kMicrosecond)->MeasureProcessCPUTime();
BENCHMARK(BM_FitStepHorseRotationsOnly)->Unit(benchmark::kMicrosecond)->MeasureProcessCPUTime();

}  // namespace

BENCHMARK_MAIN();
