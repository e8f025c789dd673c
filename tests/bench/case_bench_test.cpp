// `bench cases` on a 3-case subset of the shared benchmark (loose bounds; the full table is a
// benchmark command, docs/benchmark.md), plus the pieces that need no data: shards, merge.
#include "a3syn/bench/case_bench.h"
#include "a3syn/pipeline/pipeline_presets.h"

#include <gtest/gtest.h>

#include <cmath>
#include <memory>
#include <string>
#include <vector>

#include "a3syn/core/errors.h"
#include "a3syn/core/file_io.h"
#include "a3syn/corr/classical_features.h"
#include "support/sanitized.h"
#include "support/shared_data.h"

namespace a3syn {
namespace {

TEST(CaseBench, ShardsPartitionTheIdsDeterministically) {
  const std::vector<std::string> ids = {"a", "b", "c", "d", "e"};
  EXPECT_EQ(shard_ids(ids, 1, 2), (std::vector<std::string>{"a", "c", "e"}));
  EXPECT_EQ(shard_ids(ids, 2, 2), (std::vector<std::string>{"b", "d"}));
  EXPECT_EQ(shard_ids(ids, 1, 1), ids);
  EXPECT_THROW(shard_ids(ids, 0, 2), InvalidInput);
  EXPECT_THROW(shard_ids(ids, 3, 2), InvalidInput);
}

TEST(CaseBench, AblationsChangeWhatTheyName) {
  CaseBenchOptions b;
  b.ablation = Ablation::sv_only;
  EXPECT_EQ(effective_options(b).stage2.rounds, 0);
  b.ablation = Ablation::no_rp;
  EXPECT_EQ(effective_options(b).fit.loss.lambda_rp, 0.0);
  b.ablation = Ablation::no_mv;
  EXPECT_EQ(effective_options(b).stage2.views, 1);
  b.ablation = Ablation::no_sdf;
  EXPECT_EQ(effective_options(b).fit.loss.sdf.lambda_contact, 0.0);
  EXPECT_FALSE(effective_options(b).settle_contact);
  b.ablation = Ablation::none;
  b.pipeline = pipeline_options(Preset::robust);
  EXPECT_EQ(effective_options(b).correspondence.filter_passes, 2);
  EXPECT_EQ(bench_settings(b)["preset"], "robust");
  EXPECT_THROW(ablation_from_name("no-such"), InvalidInput);
}

TEST(CaseBench, FeaturesRefuseTheIdMatchCorruptions) {
  CaseBenchOptions b;
  b.corruption.outliers = 0.2;
  EXPECT_NO_THROW(check_bench_options(b));  // ids: the corruptions act on them
  b.features = CaseFeatures::classical;
  for (auto set :
       {+[](MatchCorruption& c) { c.outliers = 0.2; }, +[](MatchCorruption& c) { c.jitter_px = 2; },
        +[](MatchCorruption& c) { c.swap_limbs = 0.1; },
        +[](MatchCorruption& c) { c.mirror_views = 0.25; }}) {
    b.corruption = {};
    set(b.corruption);
    EXPECT_THROW(check_bench_options(b), InvalidInput) << b.corruption.label();
  }
  b.corruption = {};
  b.relight = true;
  EXPECT_NO_THROW(check_bench_options(b));
  EXPECT_EQ(case_features_from_name("classical"), CaseFeatures::classical);
  EXPECT_THROW(case_features_from_name("dino"), InvalidInput);
}

TEST(CaseBench, FeaturesAndRelightAreInTheSettingsAndLabels) {
  const nlohmann::json plain = bench_settings({});
  EXPECT_FALSE(plain.contains("features"));  // earlier exact runs keep their resume keys
  EXPECT_FALSE(plain.contains("relight"));
  CaseBenchOptions b;
  b.features = CaseFeatures::classical;
  b.relight = true;
  const nlohmann::json s = bench_settings(b);
  EXPECT_EQ(s["features"], "classical");
  EXPECT_EQ(s["relight"]["tint_spread"], b.relighting.tint_spread);
  EXPECT_NE(s, plain);
  const std::string md = bench_markdown(bench_document({}, s, 0));
  EXPECT_NE(md.find("correspondences classical, relit"), std::string::npos) << md;
  EXPECT_NE(md.find("| full, classical, relit"), std::string::npos) << md;
  EXPECT_FALSE(s.contains("feature_options"));  // the matcher's defaults: earlier keys stay
  b.matching.rematch_search_px = 24;  // a guided re-match is another run: its own resume key
  const nlohmann::json g = bench_settings(b);
  EXPECT_EQ(g["feature_options"]["rematch_search_px"], 24.0);
  EXPECT_EQ(g["feature_options"]["search_centre"], "median");
  EXPECT_FALSE(g["feature_options"].contains("rematch_shrink"));
  EXPECT_NE(g, s);
  b.matching.rematch_shrink = 0.5;
  const nlohmann::json h = bench_settings(b);
  EXPECT_EQ(h["feature_options"]["rematch_shrink"], 0.5);
  EXPECT_NE(h, g);
  b.classical.chroma_gradients = true;  // the extractor's options are part of the key too
  const nlohmann::json c = bench_settings(b);
  EXPECT_EQ(c["feature_options"]["chroma_gradients"], true);
  EXPECT_FALSE(c["feature_options"].contains("log_chroma"));
  ClassicalFeatureOptions fine = b.classical;
  fine.scales = {0.008, 0.016};
  fine.log_chroma = true;
  b.rematch_classical = fine;
  const nlohmann::json r = bench_settings(b);
  EXPECT_EQ(r["feature_options"]["rematch_classical"]["scales"], fine.scales);
  EXPECT_EQ(r["feature_options"]["rematch_classical"]["log_chroma"], true);
  EXPECT_EQ(r["feature_options"]["rematch_classical"]["chroma_gradients"], true);
  EXPECT_NO_THROW(check_bench_options(b));
  b.features = CaseFeatures::ids;  // a re-match extractor is classical's
  EXPECT_THROW(check_bench_options(b), InvalidInput);
}

TEST(CaseBench, TorchscriptFeaturesNeedTheirExtractorAndNameTheModel) {
  CaseBenchOptions b;
  b.features = case_features_from_name("torchscript");
  EXPECT_EQ(case_features_name(b.features), "torchscript");
  EXPECT_THROW(check_bench_options(b), InvalidInput);  // no --feature-model
  b.make_extractor = [] { return std::make_unique<ClassicalFeatureExtractor>(); };
  b.feature_model = "/models/dinov2.pt (image 518, patch 14, upsample 1)";
  EXPECT_NO_THROW(check_bench_options(b));
  b.audit_matches = true;
  EXPECT_NO_THROW(check_bench_options(b));
  b.audit_matches = false;
  b.corruption.jitter_px = 2;
  EXPECT_THROW(check_bench_options(b), InvalidInput);  // moves exact matches it does not use
  b.corruption = {};
  const nlohmann::json s = bench_settings(b);
  EXPECT_EQ(s["features"], "torchscript");
  EXPECT_EQ(s["feature_model"], b.feature_model);
  b.feature_model = "/models/dinov2.pt (image 448, patch 14, upsample 1)";
  EXPECT_NE(bench_settings(b), s);  // another model's case is not resumed as this one's
  b.matching.rematch_search_px = 24;
  EXPECT_EQ(bench_settings(b)["feature_options"]["rematch_search_px"], 24.0);
}

nlohmann::json fake_case(const std::string& id, double pct, bool airborne, double contact) {
  const nlohmann::json block = {{"joint_error_pct", pct},
                                {"joint_error_m", pct / 100},
                                {"vertex_error_pct", pct},
                                {"non_collision", 1.0},
                                {"contact", contact}};
  nlohmann::json c = block;
  c["id"] = id;
  c["seconds"] = 1.0;
  c["airborne"] = airborne;
  c["initial"] = block;
  return c;
}

TEST(CaseBench, MergeJoinsShardsAndRefusesOverlaps) {
  const nlohmann::json settings = bench_settings({});
  const nlohmann::json a = bench_document(
      nlohmann::json::array({fake_case("x", 1.0, false, 1.0), fake_case("z", 3.0, true, 0.0)}),
      settings, 5);
  const nlohmann::json b =
      bench_document(nlohmann::json::array({fake_case("y", 2.0, false, 0.0)}), settings, 7);
  const nlohmann::json m = merge_benches({a, b});
  ASSERT_EQ(m["cases"].size(), 3u);
  EXPECT_EQ(m["cases"][1]["id"], "y");
  EXPECT_DOUBLE_EQ(m["summary"]["joint_error_pct"].get<double>(), 2.0);
  EXPECT_DOUBLE_EQ(m["summary"]["contact_grounded"].get<double>(), 0.5);
  EXPECT_DOUBLE_EQ(m["summary"]["contact_airborne"].get<double>(), 0.0);
  EXPECT_DOUBLE_EQ(m["summary"]["wall_seconds"].get<double>(), 7.0);
  EXPECT_THROW(merge_benches({a, a}), InvalidInput);
  // One case that is not in an array (what a braced {case} is under clang) is refused.
  EXPECT_THROW(bench_document(fake_case("q", 1.0, false, 1.0), settings, 1), InvalidInput);
  CaseBenchOptions other;
  other.ablation = Ablation::no_rp;
  EXPECT_THROW(merge_benches({a, bench_document({}, bench_settings(other), 1)}), InvalidInput);
  const std::string md = bench_markdown(m);
  EXPECT_NE(md.find("| Initial |"), std::string::npos);
  EXPECT_NE(md.find("| full |"), std::string::npos);
}

TEST(CaseBench, ThreeSharedCasesComeCloseToTheirTargets) {
  A3SYN_REQUIRE_SHARED("benchmark/cases.json", "assets/rigs/KhronosFox.glb", "assets/rigs/Fox.glb",
                       "assets/rigs/RobotExpressive.glb", "assets/scenes/chair.glb",
                       "assets/scenes/meadow.glb", "assets/scenes/stairs.glb");
  const std::filesystem::path out = test::temp_dir("a3syn_bench_cases");
  CaseBenchOptions b;
  b.pipeline = pipeline_options();  // the command line's default preset
  // Smaller views and SDF than the benchmark's defaults keep the test short.
  b.pipeline.image_size = 256;
  b.pipeline.sdf.resolution = 64;
  b.contact_sheet = true;
  const std::filesystem::path cases = test::shared_dir() / "benchmark/cases.json";
  nlohmann::json all = nlohmann::json::array();
  std::vector<std::string> ids = {"fox_meadow_walk", "kfox_chair_stand", "robot_stairs_stand"};
  // Sanitized (CI's ASan build, several times slower) one case shows the same wiring.
  if (test::kSanitized) ids.resize(1);
  for (const std::string& id : ids) {
    const nlohmann::json s = run_bench_case(cases, test::shared_dir(), id, out, b);
    std::printf(
        "%s: joint error %.2f%% (initial %.2f%%), vertex %.2f%%, non-collision %.4f, "
        "contact %.0f, %.1f s\n",
        id.c_str(), s["joint_error_pct"].get<double>(),
        s["initial"]["joint_error_pct"].get<double>(), s["vertex_error_pct"].get<double>(),
        s["non_collision"].get<double>(), s["contact"].get<double>(), s["seconds"].get<double>());
    EXPECT_LT(s["joint_error_pct"].get<double>(), 10.0) << id;
    EXPECT_LT(s["joint_error_pct"].get<double>(), s["initial"]["joint_error_pct"].get<double>())
        << id;
    EXPECT_GE(s["non_collision"].get<double>(), 0.95) << id;
    EXPECT_FALSE(s["airborne"].get<bool>()) << id;
    EXPECT_TRUE(std::filesystem::exists(out / id / "posed.glb")) << id;
    EXPECT_TRUE(std::filesystem::exists(out / id / "result.json")) << id;
    EXPECT_TRUE(std::filesystem::exists(out / id / "contact_sheet.png")) << id;
    all.push_back(s);
  }
  // A finished case is read back, not run again.
  const nlohmann::json again = run_bench_case(cases, test::shared_dir(), "fox_meadow_walk", out, b);
  EXPECT_EQ(again["seconds"], all[0]["seconds"]);
  const nlohmann::json doc = bench_document(all, bench_settings(b), 0);
  EXPECT_LT(doc["summary"]["joint_error_pct"].get<double>(),
            doc["summary"]["initial"]["joint_error_pct"].get<double>());
}

//! One case at 256 px, relit, matched on the images with these features, no contact sheet.
CaseBenchOptions small_relit_case(CaseFeatures features) {
  CaseBenchOptions b;
  b.pipeline = pipeline_options();
  b.pipeline.image_size = 256;
  b.pipeline.sdf.resolution = 64;
  b.contact_sheet = false;
  b.features = features;
  b.relight = true;
  return b;
}

TEST(CaseBench, ClassicalRelitCaseRunsOnTheImages) {
  A3SYN_REQUIRE_SHARED("benchmark/cases.json", "assets/rigs/KhronosFox.glb",
                       "assets/scenes/chair.glb");
  const std::filesystem::path out = test::temp_dir("a3syn_bench_cases_classical");
  const CaseBenchOptions b = small_relit_case(CaseFeatures::classical);
  const std::filesystem::path cases = test::shared_dir() / "benchmark/cases.json";
  const nlohmann::json s = run_bench_case(cases, test::shared_dir(), "kfox_chair_stand", out, b);
  std::printf("kfox_chair_stand, classical, relit, 256 px: joint error %.2f%% (initial %.2f%%)\n",
              s["joint_error_pct"].get<double>(), s["initial"]["joint_error_pct"].get<double>());
  // Loose: the wiring, not the matcher's quality (docs/benchmark.md has the table; this case
  // went from 3.58% to 2.52% when the test was written).
  EXPECT_LT(s["joint_error_pct"].get<double>(), s["initial"]["joint_error_pct"].get<double>());
  const nlohmann::json result = read_json_file(out / "kfox_chair_stand" / "result.json");
  EXPECT_NE(result.dump().find("\"classical\""), std::string::npos);
  EXPECT_NE(result.dump().find("relight_seed"), std::string::npos);
}

namespace {
//! Classical features under another name, counting their images.
class CountingExtractor : public ClassicalFeatureExtractor {
 public:
  explicit CountingExtractor(int* images) : images_(images) {}
  std::string name() const override { return "counting"; }
  FeatureMap extract(const Image& image, const Image* mask) override {
    ++*images_;
    return ClassicalFeatureExtractor::extract(image, mask);
  }

 private:
  int* images_;
};
}  // namespace

// --features torchscript: the case's matcher runs on the extractor make_extractor makes, one per
// case (a stand-in here: the classical features under another name).
TEST(CaseBench, LearnedFeaturesComeFromTheirFactory) {
  A3SYN_REQUIRE_SHARED("benchmark/cases.json", "assets/rigs/KhronosFox.glb",
                       "assets/scenes/chair.glb");
  const std::filesystem::path out = test::temp_dir("a3syn_bench_cases_torchscript");
  CaseBenchOptions b = small_relit_case(CaseFeatures::torchscript);
  b.pipeline.stage2.rounds = 1;
  int made = 0, images = 0;
  b.make_extractor = [&] {
    ++made;
    return std::make_unique<CountingExtractor>(&images);
  };
  b.feature_model = "counting";
  const std::filesystem::path cases = test::shared_dir() / "benchmark/cases.json";
  const nlohmann::json s = run_bench_case(cases, test::shared_dir(), "kfox_chair_stand", out, b);
  EXPECT_EQ(made, 1);
  EXPECT_GE(images, 2 * (1 + 4));  // stage 1's view and round 1's four, ours and the proposal
  // The wiring, not the extractor (the classical features: 3.58% to 2.56% when written).
  EXPECT_LT(s["joint_error_pct"].get<double>(), s["initial"]["joint_error_pct"].get<double>());
  const nlohmann::json saved = read_json_file(out / "kfox_chair_stand" / "score.json");
  EXPECT_EQ(saved["settings_key"], s["settings_key"]);
}

}  // namespace
}  // namespace a3syn
