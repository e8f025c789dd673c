// Gradients and recovery on real rigs: the built-in procedural quadruped (always) and the
// shared ShibaInu / Horse (skipped with the reason when ../shared is absent). The full
// per-asset table is `a3syn bench fit --object ...` (docs in the report).
#include <gtest/gtest.h>

#include <cstdio>
#include <numeric>
#include <vector>

#include "a3syn/asset/load.h"
#include "a3syn/bench/recovery.h"
#include "a3syn/bench/synthetic_targets.h"
#include "a3syn/core/bounding_box.h"
#include "a3syn/examples/example_quadruped.h"
#include "a3syn/optim/objective.h"
#include "support/sanitized.h"
#include "support/shared_data.h"
#include "test_rig.h"

namespace a3syn {
namespace {

constexpr double kTol = 1e-5;

RiggedAsset shiba() { return load_asset(test::shared_dir() / "assets" / "rigs" / "ShibaInu.glb"); }

//! Whole-step gradient (BC over two views, RP, SDF push-out and pull) and the chain alone.
void check_all_gradients(const RiggedAsset& asset) {
  const Articulation model(asset, rest_state(asset));
  const int B = model.bone_count();
  ASSERT_GT(B, 5);
  std::mt19937 rng(21);
  ChainState st;
  FitParameters rest = rest_parameters(B, Similarity{});
  chain_forward_matrices(model, rest, st);
  chain_forward_vertices(model, st);
  const double size = bounding_box(st.y).longest_side();
  FitParameters target = test::random_parameters(B, rng, 0.3);
  target.T = Similarity::from_yaw(1.0 / size, 30, Vec3::Zero());
  FitParameters p = test::random_parameters(B, rng, 0.2);
  p.T = Similarity::from_yaw(1.0 / size, 40, Vec3(0.01, 0.02, 0));
  chain_forward_matrices(model, target, st);
  chain_forward_vertices(model, st);
  std::vector<FitView> views;
  for (double az : {30.0, 200.0}) {
    FitView v;
    v.camera = orbit_camera(Vec3(0, 0.3, 0), 3.0, az, 25);
    v.clusters = bone_correspondence(
                     model.vertex_bone(), B,
                     exact_matches(v.camera, st.y,
                                   visible_vertices(v.camera, st.y, model.skinning().triangles)))
                     .clusters;
    ASSERT_GT(v.clusters.size(), 5u);
    views.push_back(v);
  }
  double low = 1e9;
  chain_forward_matrices(model, p, st);
  chain_forward_vertices(model, st);
  for (const Vec3& y : st.y) low = std::min(low, y.y());
  for (double floor : {low + 0.03, low - 0.05}) {  // push out, pull to contact
    const PlaneSdf plane(Vec3(0.05, 1, 0.02), floor);
    FitObjective obj(model, views, &plane);
    const VecX x = pack(p);
    VecX g;
    const LossTerms t = obj.evaluate(x, &g);
    EXPECT_EQ(t.sdf_pulling, floor < low);
    const VecX fd = test::central_differences(
        [&](const VecX& y) { return obj.evaluate(y, nullptr).total; }, x, 1e-6);
    const double err = test::relative_error(g, fd);
    EXPECT_LT(err, kTol) << "floor " << floor;
    std::printf(
        "[ numbers  ] %zu vertices, %d bones, %s: whole-step gradient vs central differences, max "
        "error / max |g| = %.2e\n",
        model.vertex_count(), B, t.sdf_pulling ? "SDF pull" : "SDF push", err);
    EXPECT_GT(g.head(3 * B).cwiseAbs().maxCoeff(), 0.0);
  }
}

TEST(AssetGradients, ProceduralQuadruped) { check_all_gradients(make_example_quadruped()); }

TEST(AssetGradients, ShibaInu) {
  A3SYN_REQUIRE_SHARED();
  check_all_gradients(shiba());
}

TEST(AssetRecovery, ProceduralQuadrupedExactTargets) {
  const RiggedAsset asset = make_example_quadruped();
  ASSERT_FALSE(asset.clips.empty());
  RecoveryOptions o;
  const RecoveryResult r = run_recovery(asset, o);
  EXPECT_GT(r.initial_error, 0.03);
  EXPECT_LE(r.final_error, 0.02) << "single view " << r.stage1_error;
}

TEST(AssetRecovery, ShibaInuAndHorseExactTargets) {
  A3SYN_REQUIRE_SHARED();
  // Sanitized (CI's ASan + UBSan build) the two fits took 89 s: Horse alone there (ShibaInu
  // is fitted sanitized by the outlier and mirrored-view tests below).
  std::vector<const char*> names = {"ShibaInu.glb", "Horse.glb"};
  if (test::kSanitized) names.erase(names.begin());
  for (const char* name : names) {
    const RiggedAsset asset = load_asset(test::shared_dir() / "assets" / "rigs" / name);
    const RecoveryResult r = run_recovery(asset, {});
    EXPECT_GT(r.initial_error, 0.05) << name;
    EXPECT_LE(r.final_error, 0.02) << name << ", single view " << r.stage1_error;
    EXPECT_LT(r.final_error, r.stage1_error) << name << ": the views resolve the depth ambiguity";
    for (bool kept : r.view_kept) EXPECT_TRUE(kept) << name;
  }
}

TEST(AssetRecovery, ShibaInuOutliersAndMirroredView) {
  A3SYN_REQUIRE_SHARED();
  const RiggedAsset asset = shiba();
  RecoveryOptions o;
  o.outlier_fraction = 0.3;
  o.correspondence = robust_correspondence_options();
  o.view_filter = robust_view_filter_options();
  const RecoveryResult noisy = run_recovery(asset, o);
  EXPECT_LE(noisy.final_error, 0.05) << "single view " << noisy.stage1_error;
  RecoveryOptions m;
  m.mirrored_view = 2;
  const RecoveryResult mirrored = run_recovery(asset, m);
  EXPECT_FALSE(mirrored.view_kept[2]) << "mirrored view loss " << mirrored.view_loss[2];
  EXPECT_GE(mirrored.view_loss[2], 1000.0);
  EXPECT_TRUE(mirrored.view_kept[0] && mirrored.view_kept[1] && mirrored.view_kept[3]);
  EXPECT_LE(mirrored.final_error, 0.02);
}

//! 30% of the matches at random pixels, the robust preset's filters and single-view depth.
RecoveryResult robust_outlier_run(const RiggedAsset& asset, unsigned seed) {
  RecoveryOptions o;
  o.outlier_fraction = 0.3;
  o.seed = seed;
  o.correspondence = robust_correspondence_options();
  o.view_filter = robust_view_filter_options();
  o.stage1_fixed_depth = true;
  return run_recovery(asset, o);
}

// 30% of the matches at random pixels, robust preset: the cases that fail with the paper's
// filters (docs/presets.md), and one where the rescue rule keeps views epsilon drops
// (RobotExpressive seed 6). `a3syn bench fit --outliers 0.3` runs all assets and seeds.
TEST(AssetRecovery, OutliersOnFormerFailures) {
  A3SYN_REQUIRE_SHARED();
  struct Case {
    RiggedAsset asset;
    unsigned seed;
    bool guard;
  };
  const auto rigs = test::shared_dir() / "assets" / "rigs";
  std::vector<Case> cases;
  cases.push_back({load_asset(rigs / "KhronosFox.glb"), 1, false});
  cases.push_back({make_example_quadruped(), 3, false});
  cases.push_back({load_asset(rigs / "RobotExpressive.glb"), 6, true});
  for (const Case& c : cases) {
    const RecoveryResult r = robust_outlier_run(c.asset, c.seed);
    const std::string name = c.asset.source.stem().string() + " seed " + std::to_string(c.seed);
    EXPECT_LE(r.final_error, 0.05) << name << ", single view " << r.stage1_error;
    if (c.guard) {
      EXPECT_FALSE(r.view_filter.note.empty()) << name;
    }
    int kept = 0;
    for (bool k : r.view_kept) kept += k ? 1 : 0;
    EXPECT_GE(kept, 2) << name;
  }
}

// The two runs of the 140 that the robust filters alone lost in the single view (72.6% and
// 117.4%): the outliers pushed the object along the camera axis, which one view cannot see.
// With the depth fixed there in stage 1 (the robust preset) both recover.
TEST(AssetRecovery, OutliersCannotPushTheSingleViewInDepth) {
  struct Case {
    RiggedAsset asset;
    unsigned seed;
  };
  std::vector<Case> cases;
  cases.push_back({make_example_quadruped(), 2});
  if (test::shared_available())
    cases.push_back({load_asset(test::shared_dir() / "assets" / "rigs" / "Fox.glb"), 5});
  for (const Case& c : cases) {
    const RecoveryResult r = robust_outlier_run(c.asset, c.seed);
    const std::string name = c.asset.source.stem().string() + " seed " + std::to_string(c.seed);
    EXPECT_LE(r.final_error, 0.05) << name << ", single view " << r.stage1_error;
    EXPECT_LE(r.stage1_error, 0.10) << name;
  }
}

TEST(AssetRecovery, RotationPenaltyKeepsLeafAnglesSmall) {
  A3SYN_REQUIRE_SHARED();
  const RiggedAsset asset = shiba();
  const RecoveryResult with = run_recovery(asset, {});
  RecoveryOptions o;
  o.fit.loss.lambda_rp = 0.0;
  const RecoveryResult without = run_recovery(asset, o);
  // Deepest bones (highest level): their mean angle with and without the penalty.
  const int deepest = *std::max_element(with.bone_level.begin(), with.bone_level.end());
  double a = 0, b = 0;
  int n = 0;
  for (std::size_t i = 0; i < with.bone_level.size(); ++i)
    if (with.bone_level[i] >= deepest - 2) {
      a += with.final_angle_deg[i];
      b += without.final_angle_deg[i];
      ++n;
    }
  EXPECT_GT(b / n, 2.0 * a / n) << "with penalty " << a / n << " deg, without " << b / n << " deg";
}

}  // namespace
}  // namespace a3syn
