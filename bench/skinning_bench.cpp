// Skinning and loading benchmarks on the shared rigs; each skips with the reason when
// ../shared (or $A3SYN_SHARED) is absent. Run with --benchmark_repetitions=5 and read the
// medians.
#include <benchmark/benchmark.h>

#include <cstdlib>
#include <filesystem>

#include "a3syn/asset/gltf_reader.h"
#include "a3syn/rig/clip_sampling.h"
#include "a3syn/rig/forward_kinematics.h"
#include "a3syn/rig/lbs.h"

namespace {

using namespace a3syn;

std::filesystem::path rig_path(const char* name) {
  const char* env = std::getenv("A3SYN_SHARED");
  return std::filesystem::path(env ? env : A3SYN_SHARED_DIR) / "assets" / "rigs" / name;
}

bool require(benchmark::State& state, const std::filesystem::path& p) {
  if (std::filesystem::exists(p)) return true;
  state.SkipWithError(("shared rig not found: " + p.string() + " (set A3SYN_SHARED)").c_str());
  return false;
}

// A posed ShibaInu: Gallop at 0.3 s, so every slot matrix is a real, non-identity transform.
struct Posed {
  RiggedAsset asset;
  SkinningData data;
  std::vector<int> order;
  RigState state;
  std::vector<Mat4> slots;
  std::vector<Vec3> positions;
};

Posed posed_shiba() {
  Posed p;
  p.asset = read_gltf(rig_path("ShibaInu.glb"));
  p.data = prepare_skinning(p.asset);
  p.order = topological_order(p.asset);
  const int clip = p.asset.find_clip("Gallop") >= 0 ? p.asset.find_clip("Gallop") : 0;
  p.state = sample_clip(p.asset, p.asset.clips.at(clip), 0.3);
  p.slots = slot_matrices(p.data, forward_kinematics(p.asset, p.order, p.state, {}));
  p.positions = morphed_positions(p.asset, p.data, p.state);
  return p;
}

//! The lbs() call alone with precomputed slot matrices (the 40 us target).
void BM_LbsShibaInu(benchmark::State& state) {
  if (!require(state, rig_path("ShibaInu.glb"))) return;
  const Posed p = posed_shiba();
  std::vector<Vec3> out;
  for (auto _ : state) {
    lbs(p.data, p.slots, p.positions, out);
    benchmark::DoNotOptimize(out.data());
    benchmark::ClobberMemory();
  }
  state.counters["vertices"] = static_cast<double>(p.data.vertex_count());
  state.counters["slots"] = static_cast<double>(p.slots.size());
}
BENCHMARK(BM_LbsShibaInu)->Unit(benchmark::kMicrosecond);

//! The whole chain: FK + slot matrices + morphs + LBS + global similarity.
void BM_SkinAssetShibaInu(benchmark::State& state) {
  if (!require(state, rig_path("ShibaInu.glb"))) return;
  const Posed p = posed_shiba();
  Pose pose;
  pose.global = Similarity::from_yaw(1.5, 30.0, Vec3(1, 0, 2));
  for (auto _ : state) {
    std::vector<Vec3> v = skin_asset(p.asset, p.data, p.order, p.state, pose);
    benchmark::DoNotOptimize(v.data());
  }
}
BENCHMARK(BM_SkinAssetShibaInu)->Unit(benchmark::kMicrosecond);

//! Clip sampling + the whole chain (what an animation player pays per frame).
void BM_SampleAndSkinShibaInu(benchmark::State& state) {
  if (!require(state, rig_path("ShibaInu.glb"))) return;
  const Posed p = posed_shiba();
  double t = 0.0;
  for (auto _ : state) {
    const RigState s = sample_clip(p.asset, p.asset.clips[0], t);
    std::vector<Vec3> v = skin_asset(p.asset, p.data, p.order, s, Pose{});
    benchmark::DoNotOptimize(v.data());
    t += 0.01;
  }
}
BENCHMARK(BM_SampleAndSkinShibaInu)->Unit(benchmark::kMicrosecond);

//! Read a ~1 MB GLB from disk and skin it once at rest (the 20 ms target).
void BM_LoadAndFirstSkinDonkey(benchmark::State& state) {
  const auto path = rig_path("Donkey.glb");
  if (!require(state, path)) return;
  for (auto _ : state) {
    const RiggedAsset a = read_gltf(path);
    const SkinningData d = prepare_skinning(a);
    std::vector<Vec3> v = skin_asset(a, d, topological_order(a), rest_state(a), Pose{});
    benchmark::DoNotOptimize(v.data());
  }
  state.counters["bytes"] = static_cast<double>(std::filesystem::file_size(path));
}
BENCHMARK(BM_LoadAndFirstSkinDonkey)->Unit(benchmark::kMillisecond);

//! The reader alone on the same file.
void BM_ReadGltfDonkey(benchmark::State& state) {
  const auto path = rig_path("Donkey.glb");
  if (!require(state, path)) return;
  for (auto _ : state) {
    const RiggedAsset a = read_gltf(path);
    benchmark::DoNotOptimize(a.nodes.data());
  }
}
BENCHMARK(BM_ReadGltfDonkey)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
