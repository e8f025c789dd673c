// The subcommands as a user runs them: --help everywhere, the demo, inspect, check, skin.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>

#include "support/run_cli.h"
#include "support/shared_data.h"

namespace fs = std::filesystem;
using a3syn::test::run_cli;

namespace {

using a3syn::test::temp_dir;

double max_vertex_error(const nlohmann::json& a, const nlohmann::json& b, double* diagonal) {
  double err = 0.0;
  double lo[3] = {1e300, 1e300, 1e300}, hi[3] = {-1e300, -1e300, -1e300};
  for (const auto& mb : b["meshes"]) {
    const nlohmann::json* ma = nullptr;
    for (const auto& m : a["meshes"])
      if (m["node"] == mb["node"]) ma = &m;
    EXPECT_NE(ma, nullptr) << "mesh of node " << mb["node"] << " missing";
    if (!ma) return 1e300;
    EXPECT_EQ((*ma)["vertices"].size(), mb["vertices"].size());
    for (std::size_t v = 0; v < mb["vertices"].size() && v < (*ma)["vertices"].size(); ++v)
      for (int k = 0; k < 3; ++k) {
        const double x = mb["vertices"][v][k].get<double>();
        lo[k] = std::min(lo[k], x);
        hi[k] = std::max(hi[k], x);
        err = std::max(err, std::abs((*ma)["vertices"][v][k].get<double>() - x));
      }
  }
  *diagonal = std::sqrt((hi[0] - lo[0]) * (hi[0] - lo[0]) + (hi[1] - lo[1]) * (hi[1] - lo[1]) +
                        (hi[2] - lo[2]) * (hi[2] - lo[2]));
  return err;
}

}  // namespace

TEST(CliCommands, HelpOnEverySubcommand) {
  for (const std::string sub : {"", "inspect", "check", "skin", "convert", "demo", "pose", "bench",
                                "bench cases", "bench merge", "bench table"}) {
    const auto r = run_cli(sub + " --help");
    EXPECT_EQ(r.exit_code, 0) << sub << ": " << r.err;
    EXPECT_NE(r.out.find("Usage"), std::string::npos) << sub;
  }
}

TEST(CliCommands, BenchCasesFlagErrorsNameTheFlag) {
  const fs::path d = temp_dir("a3syn_cli_bench_cases");
  const fs::path cases = d / "cases.json";
  { std::ofstream(cases) << R"({"format": "a3syn-cases/1", "cases": [{"id": "a"}]})"; }
  const std::string base = "bench cases '" + cases.string() + "' --root '" + d.string() + "' -o '" +
                           (d / "out").string() + "'";
  auto r = run_cli(base + " --shard 3/2");
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_NE(r.err.find("--shard"), std::string::npos) << r.err;
  r = run_cli(base + " --ids nope");
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_NE(r.err.find("--ids"), std::string::npos) << r.err;
  r = run_cli(base + " --ablation no-such");
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_FALSE(fs::exists(d / "out" / "bench.json"));
}

// --seeds: one run per seed in its own folder, and their summary; --seed with it is refused.
TEST(CliCommands, BenchCasesAtSeveralSeeds) {
  A3SYN_REQUIRE_SHARED("benchmark/cases.json");
  const fs::path d = temp_dir("a3syn_cli_bench_seeds");
  const std::string base = "bench cases '" +
                           (a3syn::test::shared_dir() / "benchmark/cases.json").string() +
                           "' --root '" + a3syn::test::shared_dir().string() +
                           "' --ids kfox_chair_stand --image-size 128 --sdf-resolution 40 "
                           "--rounds 1 --no-contact-sheet -q -o '" +
                           (d / "out").string() + "'";
  const auto both = run_cli(base + " --seed 1 --seeds 0,1");
  EXPECT_EQ(both.exit_code, 2) << both.err;
  EXPECT_FALSE(fs::exists(d / "out"));
  const auto r = run_cli(base + " --seeds 0,3");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto doc = nlohmann::json::parse(a3syn::test::slurp(d / "out" / "seeds.json"));
  ASSERT_EQ(doc["runs"].size(), 2u);
  double sum = 0;
  for (const char* seed : {"0", "3"}) {
    const auto bench = nlohmann::json::parse(
        a3syn::test::slurp(d / "out" / ("seed-" + std::string(seed)) / "bench.json"));
    EXPECT_EQ(bench["summary"]["settings"]["pipeline"]["seed"], std::stoi(seed)) << seed;
    sum += bench["summary"]["joint_error_pct"].get<double>();
  }
  EXPECT_DOUBLE_EQ(doc["summary"]["joint_error_pct_mean"].get<double>(), sum / 2);
  EXPECT_TRUE(fs::exists(d / "out" / "seeds.md"));
  fs::remove_all(d);
}

// A case that fails at every seed: each seed's run still writes the other cases, the later
// seeds still run, and there is no summary over the seeds.
TEST(CliCommands, BenchCasesAtSeveralSeedsGoesOnPastAFailedCase) {
  A3SYN_REQUIRE_SHARED("benchmark/cases.json");
  const fs::path d = temp_dir("a3syn_cli_bench_seeds_failed");
  nlohmann::json file =
      nlohmann::json::parse(a3syn::test::slurp(a3syn::test::shared_dir() / "benchmark/cases.json"));
  nlohmann::json cases = nlohmann::json::array();
  for (const nlohmann::json& c : file["cases"])
    if (c["id"] == "kfox_chair_stand") {
      cases.push_back(c);
      nlohmann::json missing = c;
      missing["id"] = "kfox_missing";
      missing["object"] = "assets/rigs/NoSuchFox.glb";
      cases.push_back(missing);
    }
  ASSERT_EQ(cases.size(), 2u);
  file["cases"] = cases;
  {
    std::ofstream out(d / "cases.json");
    out << file.dump(1);
  }
  const auto r = run_cli("bench cases '" + (d / "cases.json").string() + "' --root '" +
                         a3syn::test::shared_dir().string() +
                         "' --image-size 128 --sdf-resolution 40 --rounds 1 --no-contact-sheet "
                         "-q --seeds 0,3 -o '" +
                         (d / "out").string() + "'");
  EXPECT_NE(r.exit_code, 0) << r.err;
  EXPECT_NE(r.err.find("NoSuchFox.glb"), std::string::npos) << r.err;
  for (const char* seed : {"seed-0", "seed-3"}) {
    const auto bench = nlohmann::json::parse(a3syn::test::slurp(d / "out" / seed / "bench.json"));
    ASSERT_EQ(bench["cases"].size(), 1u) << seed;
    EXPECT_EQ(bench["cases"][0]["id"], "kfox_chair_stand") << seed;
  }
  EXPECT_FALSE(fs::exists(d / "out" / "seeds.json"));
  fs::remove_all(d);
}

TEST(CliCommands, DemoWritesAnAssetThatInspectsAndChecks) {
  const fs::path d = temp_dir("a3syn_cli_demo");
  const auto r = run_cli("demo -q --image-size 96 --supersample 1 --sdf-resolution 40 -o '" +
                         d.string() + "'");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  ASSERT_TRUE(fs::exists(d / "posed.glb"));
  const auto inspect = run_cli("inspect --json '" + (d / "posed.glb").string() + "'");
  ASSERT_EQ(inspect.exit_code, 0) << inspect.err;
  const auto j = nlohmann::json::parse(inspect.out);
  EXPECT_EQ(j["skins"].size(), 1u);
  EXPECT_GE(j["skins"][0]["joints"].get<int>(), 15);
  ASSERT_EQ(j["clips"].size(), 1u);  // the pose action only
  const auto check = run_cli("check '" + (d / "posed.glb").string() + "'");
  EXPECT_EQ(check.exit_code, 0) << check.out << check.err;
  EXPECT_EQ(check.out.find("FAIL"), std::string::npos) << check.out;
  fs::remove_all(d);
}

TEST(CliCommands, SkinMatchesEverySharedReference) {
  A3SYN_REQUIRE_SHARED();
  const fs::path d = temp_dir("a3syn_cli_skin");
  for (const auto& e : fs::directory_iterator(a3syn::test::shared_dir() / "reference")) {
    const auto ref = nlohmann::json::parse(a3syn::test::slurp(e.path()));
    const fs::path asset =
        a3syn::test::shared_dir() / "assets" / "rigs" / ref["asset"].get<std::string>();
    const fs::path out = d / e.path().filename();
    const auto r = run_cli(
        "skin '" + asset.string() + "' --clip " + ref["clip"].get<std::string>() + " --time " +
        std::to_string(ref["time"].get<double>()) + " -o '" + out.string() + "'");
    ASSERT_EQ(r.exit_code, 0) << r.err;
    const auto got = nlohmann::json::parse(a3syn::test::slurp(out));
    double diagonal = 0;
    const double err = max_vertex_error(got, ref, &diagonal);
    EXPECT_LE(err, 1e-4 * diagonal)
        << e.path().filename() << ": max error " << err << " diagonal " << diagonal;
    ASSERT_EQ(got["joints"].size(), ref["joints"].size());
  }
  fs::remove_all(d);
}

TEST(CliCommands, CheckPassesEverySharedRig) {
  A3SYN_REQUIRE_SHARED();
  for (const auto& e : fs::directory_iterator(a3syn::test::shared_dir() / "assets" / "rigs")) {
    if (e.path().extension() != ".glb") continue;
    const auto r = run_cli("check --json '" + e.path().string() + "'");
    EXPECT_EQ(r.exit_code, 0) << e.path().filename() << "\n" << r.out << r.err;
    const auto j = nlohmann::json::parse(r.out);
    EXPECT_NE(j["status"], "FAIL") << e.path().filename();
  }
}
