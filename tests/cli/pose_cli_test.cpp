// `a3syn pose` and `a3syn demo` end to end: the outputs and the report, bad input with the
// usual exit codes and no half-written output directory, a prompt no clip matches, and a few
// shared benchmark cases (skipped without ../shared).
#include <gtest/gtest.h>

#include <filesystem>
#include <nlohmann/json.hpp>
#include <regex>
#include <string>
#include <vector>

#include "a3syn/asset/asset_edit.h"
#include "a3syn/asset/gltf_writer.h"
#include "a3syn/examples/example_quadruped.h"
#include "a3syn/examples/example_scene.h"
#include "asset/writer_fixtures.h"
#include "support/run_cli.h"
#include "support/sanitized.h"
#include "support/shared_data.h"

namespace fs = std::filesystem;
using a3syn::test::run_cli;
using a3syn::test::slurp;

namespace {

const std::string kSmall = " --image-size 96 --supersample 1 --sdf-resolution 40 ";

fs::path temp_dir(const std::string& name) {
  const fs::path d = fs::temp_directory_path() / (name + "_" + std::to_string(::getpid()));
  fs::remove_all(d);
  fs::create_directories(d);
  return d;
}

//! The example quadruped and a built-in scene as files, as a user would have them.
struct Files {
  fs::path dir, rig, scene;
  Files() {
    dir = temp_dir("a3syn_pose_files");
    rig = dir / "quadruped.glb";
    scene = dir / "stairs.glb";
    a3syn::write_gltf(a3syn::make_example_quadruped(), rig);
    a3syn::write_gltf(
        a3syn::asset_from_triangle_mesh(a3syn::make_example_scene("meadow"), "meadow"), scene);
  }
  ~Files() { fs::remove_all(dir); }
  std::string args(const std::string& prompt) const {
    return "pose --object '" + rig.string() + "' --scene '" + scene.string() + "' --prompt '" +
           prompt + "'" + kSmall;
  }
};

bool partial_left(const fs::path& out) { return fs::exists(out.string() + ".partial"); }

}  // namespace

TEST(PoseCli, DemoWritesEveryOutputAndAReportWhoseImagesExist) {
  const fs::path d = temp_dir("a3syn_demo_report") / "out";
  const auto r = run_cli("demo" + kSmall + "-o '" + d.string() + "'");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(r.out, (d / "report.html").string() + "\n");
  for (const char* f :
       {"posed.glb", "initial.glb", "result.json", "timings.json", "convergence.png", "report.html",
        "views/final.png", "views/stage1_overlay.png", "stages/stage1.json"})
    EXPECT_TRUE(fs::exists(d / f)) << f;
  EXPECT_FALSE(partial_left(d));
  // Progress: one line per stage and round.
  for (const char* l : {"stage 1:", "stage 2 round 1:", "stage 2 round 3:"})
    EXPECT_NE(r.err.find(l), std::string::npos) << r.err;
  const auto j = nlohmann::json::parse(slurp(d / "result.json"));
  EXPECT_GE(j["metrics"]["non_collision"].get<double>(), 0.99);
  EXPECT_EQ(j["metrics"]["contact"].get<double>(), 1.0);
  EXPECT_GE(j["A"].size(), 15u);
  EXPECT_EQ(j["clip_choice"]["clip"], "graze");
  EXPECT_EQ(j["status"], "ok");
  EXPECT_TRUE(j["problems"].empty());
  EXPECT_EQ(j["options"]["preset"], "robust");  // the default (docs/presets.md)
  EXPECT_EQ(j["options"]["loss"]["contact_pull"], "touching");
  // Wall times are in timings.json, so result.json replays byte for byte.
  EXPECT_FALSE(j.contains("seconds"));
  const auto t = nlohmann::json::parse(slurp(d / "timings.json"));
  for (const char* k : {"sdf", "stage1", "stage2_round1", "stage2_round3", "outputs"})
    EXPECT_TRUE(t["seconds"].contains(k)) << k;
  const std::string html = slurp(d / "report.html");
  const std::regex src("src=\"([^\"]+)\"");
  int images = 0;
  for (auto it = std::sregex_iterator(html.begin(), html.end(), src); it != std::sregex_iterator();
       ++it) {
    ++images;
    EXPECT_TRUE(fs::exists(d / (*it)[1].str())) << (*it)[1].str();
  }
  EXPECT_GE(images, 20);
  const a3syn::test::ValidatorResult v = a3syn::test::run_gltf_validator(d / "posed.glb");
  if (v.available) {
    EXPECT_EQ(v.exit_code, 0) << v.output;
    EXPECT_EQ(nlohmann::json::parse(v.output, nullptr, false)["errors"], 0) << v.output;
  }
  // -q prints nothing.
  const auto q = run_cli("demo -q" + kSmall + "--rounds 0 -o '" + d.string() + "'");
  EXPECT_EQ(q.exit_code, 0) << q.err;
  EXPECT_EQ(q.out + q.err, "");
  fs::remove_all(d.parent_path());
}

// --preset sets its fields first, wherever it stands; a single-value flag overrides one.
TEST(PoseCli, PresetFirstThenSingleFlags) {
  const fs::path d = temp_dir("a3syn_demo_preset") / "out";
  const auto r =
      run_cli("demo -q --rounds 0 --stage1-steps 5 --contact-pull touching --preset paper" +
              kSmall + "-o '" + d.string() + "'");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto o = nlohmann::json::parse(slurp(d / "result.json"))["options"];
  EXPECT_EQ(o["preset"], "paper");
  EXPECT_EQ(o["loss"]["contact_pull"], "touching");
  EXPECT_EQ(o["stage1"]["fixed_depth"], false);
  EXPECT_EQ(o["correspondence"]["center"], "mean");
  EXPECT_EQ(run_cli("demo --preset fast -o '" + d.string() + "'").exit_code, 2);
  fs::remove_all(d.parent_path());
}

TEST(PoseCli, BadInputLeavesNoOutputDirectory) {
  const Files f;
  const fs::path out = f.dir / "out";
  const auto outside = run_cli(f.args("a dog walking") + "--at 100,0,0 -o '" + out.string() + "'");
  EXPECT_EQ(outside.exit_code, 2) << outside.err;
  EXPECT_NE(outside.err.find("a3syn: error: --at 100,0,0 is outside the scene"), std::string::npos)
      << outside.err;
  EXPECT_FALSE(fs::exists(out));
  EXPECT_FALSE(partial_left(out));
  const auto bad_at = run_cli(f.args("a dog walking") + "--at 1,2 -o '" + out.string() + "'");
  EXPECT_EQ(bad_at.exit_code, 2);
  EXPECT_NE(bad_at.err.find("--at"), std::string::npos) << bad_at.err;
  const auto no_prompt = run_cli("pose --object '" + f.rig.string() + "' --scene '" +
                                 f.scene.string() + "' --at 0,0,0 -o '" + out.string() + "'");
  EXPECT_EQ(no_prompt.exit_code, 2);
  EXPECT_NE(no_prompt.err.find("--prompt"), std::string::npos) << no_prompt.err;
  const auto unwritable = run_cli(f.args("a dog walking") + "--at 0,0,0 -o /proc/a3syn_out");
  EXPECT_EQ(unwritable.exit_code, 2) << unwritable.err;
  EXPECT_NE(unwritable.err.find("a3syn: error: -o /proc/a3syn_out"), std::string::npos)
      << unwritable.err;
  const auto oracle =
      run_cli(f.args("a dog walking") + "--at 0,0,0 --proposals oracle -o '" + out.string() + "'");
  EXPECT_EQ(oracle.exit_code, 2);
  EXPECT_NE(oracle.err.find("--case"), std::string::npos) << oracle.err;
  EXPECT_FALSE(fs::exists(out));
  EXPECT_FALSE(partial_left(out));
}

TEST(PoseCli, HugeObjectWarnsAndUnmatchedPromptFallsBack) {
  const Files f;
  const fs::path out = f.dir / "huge";
  const auto r = run_cli(f.args("a dog doing a handstand") +
                         "--rounds 1 --at 0,0,0 --size 120 -o '" + out.string() + "'");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.err.find("a3syn: warning: the object (longest side 120)"), std::string::npos)
      << r.err;
  const auto j = nlohmann::json::parse(slurp(out / "result.json"));
  EXPECT_TRUE(j["clip_choice"]["fallback"].get<bool>());
  EXPECT_NE(j["clip_choice"]["clip_reason"].get<std::string>().find("first clip 'walk'"),
            std::string::npos)
      << j["clip_choice"];
  EXPECT_EQ(j["warnings"].size(), 1u);
}

TEST(PoseCli, SharedCasesRunWithClipProposals) {
  A3SYN_REQUIRE_SHARED();
  const fs::path root = a3syn::test::shared_dir();
  const fs::path d = temp_dir("a3syn_pose_shared");
  std::vector<std::string> ids = {"shiba_meadow_graze", "fox_tree_rest", "husky_room_table"};
  // Sanitized (CI's ASan build, several times slower) one case shows the same wiring.
  if (a3syn::test::kSanitized) ids.resize(1);
  for (const std::string& id : ids) {
    const fs::path out = d / id;
    const auto r =
        run_cli("pose -q --case '" + (root / "benchmark" / "cases.json").string() + "' --root '" +
                root.string() + "' --id " + id +
                " --proposals clip --image-size 128 --sdf-resolution 96 -o '" + out.string() + "'");
    ASSERT_EQ(r.exit_code, 0) << id << ": " << r.err;
    const auto j = nlohmann::json::parse(slurp(out / "result.json"));
    EXPECT_GE(j["metrics"]["non_collision"].get<double>(), 0.99) << id;
    EXPECT_EQ(j["metrics"]["contact"].get<double>(), 1.0) << id;
    EXPECT_EQ(j["case"], id);
  }
  fs::remove_all(d);
}

TEST(PoseCli, OwnProposalImagesWaitWithStatus4AndResume) {
  const Files f;
  const fs::path out = f.dir / "out", mine = f.dir / "mine";
  const std::string cmd = f.args("a dog walking") +
                          "-q --at 0,0,0 --rounds 0 --preset features --match-rematch-search-px 12 "
                          "--tau 0.4 --proposals images '" +
                          mine.string() + "' -o '" + out.string() + "'";
  const auto early = run_cli(cmd + " --resume");
  EXPECT_EQ(early.exit_code, 2) << early.err;
  EXPECT_NE(early.err.find("--resume"), std::string::npos) << early.err;

  const auto wait = run_cli(cmd);
  ASSERT_EQ(wait.exit_code, 4) << wait.err;
  EXPECT_EQ(wait.err.rfind("a3syn: waiting: ", 0), 0u) << wait.err;
  EXPECT_EQ(std::count(wait.err.begin(), wait.err.end(), '\n'), 1) << wait.err;
  const fs::path work = out.string() + ".partial";
  EXPECT_FALSE(fs::exists(out));
  EXPECT_NE(slurp(work / "WAITING.txt").find((mine / "stage1_proposal.png").string()),
            std::string::npos);
  // A retouched render, in its simplest form: the render itself.
  fs::create_directories(mine);
  fs::copy_file(work / "views" / "stage1_render.png", mine / "stage1_proposal.png");
  const auto resumed = run_cli(cmd + " --resume");
  ASSERT_EQ(resumed.exit_code, 0) << resumed.err;
  const nlohmann::json result = nlohmann::json::parse(slurp(out / "result.json"));
  EXPECT_EQ(result["backends"]["correspondence"]["name"], "classical") << result["backends"];
  // The preset's matcher part, a --match-* flag overriding one field of it.
  EXPECT_EQ(result["options"]["preset"], "features");
  EXPECT_EQ(result["options"]["stage1"]["rematch"], 4);
  EXPECT_EQ(result["options"]["correspondence"]["tau"], 0.4);
  // What each filter took from the stage-1 match, the score filter included.
  const nlohmann::json& proposal = result["stages"][0]["proposal"];
  for (const char* k : {"matches", "dropped_score", "dropped_small", "dropped_outlier"})
    EXPECT_TRUE(proposal.contains(k)) << k << " " << proposal;
  const nlohmann::json& m = result["backends"]["correspondence"]["matching"];
  EXPECT_EQ(m["rematch_search_px"], 12.0) << m;
  EXPECT_EQ(m["search_px"], 0.0) << m;
  EXPECT_EQ(m["mutual"], true) << m;
  EXPECT_FALSE(fs::exists(out / "WAITING.txt"));

  const auto no_dir = run_cli(f.args("a dog walking") + "--at 0,0,0 --proposals images -o '" +
                              (f.dir / "other").string() + "'");
  EXPECT_EQ(no_dir.exit_code, 2) << no_dir.err;
  EXPECT_NE(no_dir.err.find("--proposals images DIR"), std::string::npos) << no_dir.err;
}
