// Feature matching benchmarks (issue 13's matcher): the classical extractor on one view and
// match_features of every visible vertex against the proposal's region, unguided (the
// default) and with the guided search (median centre: a second, restricted pass). The pair
// is the built-in quadruped in two frames of its walk (tests/pipeline/
// feature_correspondence_test.cpp's), so it always runs. Run with --benchmark_repetitions=5
// and read the medians (real_time: the matrix products use every core).
#include <benchmark/benchmark.h>

#include <memory>
#include <vector>

#include "a3syn/corr/classical_features.h"
#include "a3syn/corr/feature_matching.h"
#include "a3syn/examples/example_quadruped.h"
#include "a3syn/examples/example_scene.h"
#include "a3syn/pipeline/view_render.h"
#include "a3syn/render/camera_ring.h"
#include "a3syn/render/mask.h"
#include "a3syn/rig/clip_sampling.h"
#include "a3syn/rig/posed_mesh.h"

namespace {

using namespace a3syn;

struct MatchPair {
  Image render, proposal, region;
  std::vector<Vec2> points;  //!< our render's visible vertex pixels
  FeatureMap ours, theirs;
};

//! One pair per image side, made once.
const MatchPair& pair_of(int size) {
  static std::vector<std::unique_ptr<MatchPair>> made;
  for (const auto& p : made)
    if (p->render.width == size) return *p;
  const RiggedAsset rig = make_example_quadruped();
  const TriangleMesh scene = make_example_scene("meadow");
  const TriangleMesh a = posed_mesh(rig, sample_clip(rig, "walk", 0.0));
  const TriangleMesh b = posed_mesh(rig, sample_clip(rig, "walk", 0.12));
  RingOptions ring;
  ring.width = ring.height = size;
  const BoundingSphere s = bounding_sphere(a.vertices);
  const Camera cam = orbit_camera(s, 35, 20, fitting_distance(s, ring), ring);
  const ViewRender ours = render_view(a, &scene, cam, 1);
  auto p = std::make_unique<MatchPair>();
  p->render = ours.layers.rgb;
  p->region = dilate_mask(ours.layers.object_mask, default_dilation_radius(size, size));
  const ProposalView view{cam, p->render, p->region};
  p->proposal = render_proposal(b, &scene, {view}, 0, 1).images.at(0);
  for (std::size_t v = 0; v < ours.pixels.size(); ++v)
    if (ours.layers.vertex_visible[v]) p->points.push_back(ours.pixels[v]);
  p->ours = classical_features(p->render, &p->region);
  p->theirs = classical_features(p->proposal, &p->region);
  made.push_back(std::move(p));
  return *made.back();
}

void BM_ClassicalFeatures(benchmark::State& state) {
  const MatchPair& p = pair_of(static_cast<int>(state.range(0)));
  for (auto _ : state) benchmark::DoNotOptimize(classical_features(p.proposal, &p.region));
}
BENCHMARK(BM_ClassicalFeatures)->Arg(256)->Arg(512)->Unit(benchmark::kMillisecond)->UseRealTime();

//! range(1): the guided search radius in pixels (0 = unguided, the default).
void BM_MatchFeatures(benchmark::State& state) {
  const MatchPair& p = pair_of(static_cast<int>(state.range(0)));
  FeatureMatchOptions o;
  o.search_px = static_cast<double>(state.range(1));
  for (auto _ : state)
    benchmark::DoNotOptimize(match_features(p.ours, p.points, p.theirs, &p.region, o));
  state.counters["points"] = static_cast<double>(p.points.size());
}
BENCHMARK(BM_MatchFeatures)
    ->Args({256, 0})
    ->Args({256, 24})
    ->Args({512, 0})
    ->Args({512, 24})
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();

}  // namespace

BENCHMARK_MAIN();
