// `a3syn fit` and `a3syn bench speed fit` end to end on the built-in quadruped.
#include <gtest/gtest.h>

#include <sys/wait.h>
#include <unistd.h>
#include <array>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <nlohmann/json.hpp>

#include "a3syn/core/file_io.h"
#include "support/shared_data.h"

namespace a3syn {
namespace {

namespace fs = std::filesystem;

struct CommandRun {
  int rc = -1;
  std::string out;
};

CommandRun run(const std::string& args) {
  const std::string cmd =
      (test::binary_dir() / "apps" / "a3syn" / "a3syn").string() + " " + args + " 2>&1";
  CommandRun r;
  FILE* p = popen(cmd.c_str(), "r");
  if (!p) return r;
  std::array<char, 4096> buf{};
  while (fgets(buf.data(), buf.size(), p)) r.out += buf.data();
  const int status = pclose(p);
  r.rc = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  return r;
}

struct FitCli : ::testing::Test {
  fs::path dir;
  void SetUp() override {
    dir = fs::temp_directory_path() / ("a3syn_fit_cli_" + std::to_string(::getpid()));
    fs::create_directories(dir);
    const CommandRun r = run("bench fit --object example --write-targets " + dir.string());
    ASSERT_EQ(r.rc, 0) << r.out;
  }
  void TearDown() override { fs::remove_all(dir); }
  std::string fit_args(const fs::path& targets) const {
    return "fit --object example --initial " + (dir / "PLACEMENT.json").string() + " --targets " +
           targets.string() + " -o " + (dir / "RESULT.json").string();
  }
};

TEST_F(FitCli, FitsWritesResultAndPlot) {
  const CommandRun r =
      run(fit_args(dir / "TARGETS.json") + " --floor -10 --plot " + (dir / "plot.png").string());
  ASSERT_EQ(r.rc, 0) << r.out;
  const nlohmann::json res = read_json_file(dir / "RESULT.json");
  EXPECT_EQ(res["status"], "done");
  EXPECT_EQ(res["format"], "a3syn-fit/1");
  EXPECT_EQ(res["log"].size(), 101u);  // four views: 100 steps
  EXPECT_LT(res["terms"]["bc"].get<double>(), res["log"][0]["bc"].get<double>());
  EXPECT_GT(fs::file_size(dir / "plot.png"), 1000u);
  EXPECT_NE(r.out.find("step  100"), std::string::npos) << r.out;
}

TEST_F(FitCli, BadTargetsGiveClearErrors) {
  nlohmann::json t = read_json_file(dir / "TARGETS.json");
  auto expect_error = [&](const nlohmann::json& bad, const std::string& part) {
    write_json_file(dir / "bad.json", bad);
    const CommandRun r = run(fit_args(dir / "bad.json"));
    EXPECT_EQ(r.rc, 2) << r.out;
    EXPECT_NE(r.out.find(part), std::string::npos) << r.out;
    EXPECT_NE(r.out.find("bad.json"), std::string::npos) << r.out;
  };
  nlohmann::json b = t;
  b["views"][0]["bones"] = nlohmann::json::array();
  for (std::size_t i = 0; i < b["views"][0]["vertices"].size(); ++i)
    b["views"][0]["bones"].push_back(nullptr);
  b["views"][0]["bones"][0] = "no_such_bone";
  expect_error(b, "bone \"no_such_bone\" does not exist");
  b = t;
  b["views"][1]["pixels"][0][1] = nullptr;
  expect_error(b, "not a finite number");
  b = t;
  b["views"][2]["vertices"] = nlohmann::json::array();
  b["views"][2]["pixels"] = nlohmann::json::array();
  b["views"][2]["scores"] = nlohmann::json::array();
  expect_error(b, "view is empty");
}

// Honest exits (issue 11 item 4): a fit that cannot have worked says `failed`, exits 1 and
// names what to try; numbers that cannot be right are bad input naming the flag.
TEST_F(FitCli, TargetsOutsideTheImageFail) {
  nlohmann::json t = read_json_file(dir / "TARGETS.json");
  for (auto& v : t["views"])
    for (auto& p : v["pixels"]) p[0] = p[0].get<double>() + 5000;
  write_json_file(dir / "far.json", t);
  const CommandRun r = run(fit_args(dir / "far.json") + " --no-view-filter --steps 20");
  EXPECT_EQ(r.rc, 1) << r.out;
  EXPECT_NE(r.out.find("outside their image"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("--targets"), std::string::npos) << r.out;
  const nlohmann::json res = read_json_file(dir / "RESULT.json");
  EXPECT_EQ(res["status"], "failed");
  EXPECT_FALSE(res["problems"].empty());
}

TEST_F(FitCli, CollapsingScaleFails) {
  const CommandRun r = run(fit_args(dir / "TARGETS.json") + " --lr-scale 3 --steps 40");
  EXPECT_EQ(r.rc, 1) << r.out;
  EXPECT_NE(r.out.find("the scale went from"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("--lr-scale"), std::string::npos) << r.out;
  EXPECT_EQ(read_json_file(dir / "RESULT.json")["status"], "failed");
}

TEST_F(FitCli, LossFarAboveTheNoiseFails) {
  // Views that disagree by 120 px sideways: no pose fits them all, and the scatter of each
  // bone's matches (the noise) is what it was.
  nlohmann::json t = read_json_file(dir / "TARGETS.json");
  for (std::size_t c = 0; c < t["views"].size(); ++c)
    for (auto& p : t["views"][c]["pixels"]) p[0] = p[0].get<double>() + (c % 2 ? 60.0 : -60.0);
  write_json_file(dir / "torn.json", t);
  const CommandRun r = run(fit_args(dir / "torn.json") + " --no-view-filter");
  EXPECT_EQ(r.rc, 1) << r.out;
  EXPECT_NE(r.out.find("far above the targets' noise"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("--steps"), std::string::npos) << r.out;
  EXPECT_EQ(read_json_file(dir / "RESULT.json")["status"], "failed");
}

TEST_F(FitCli, BadNumbersAreBadInputNamingTheFlag) {
  struct Case {
    std::string args, flag;
  };
  for (const Case& c :
       {Case{fit_args(dir / "TARGETS.json") + " --steps -5", "--steps"},
        Case{"fit --object example --initial " + (dir / "PLACEMENT.json").string() + " --targets " +
                 (dir / "TARGETS.json").string() + " -o " + (dir / "r.txt").string(),
             "-o"},
        Case{fit_args(dir / "TARGETS.json") + " --plot " + (dir / "p.jpg").string(), "--plot"},
        Case{"render --object example -o " + (dir / "x.jpg").string(), "-o"},
        Case{"render --object example --view 30,100 -o " + (dir / "x.png").string(), "--view"}}) {
    const CommandRun r = run(c.args);
    EXPECT_EQ(r.rc, 2) << c.args << "\n" << r.out;
    EXPECT_NE(r.out.find(c.flag), std::string::npos) << r.out;
    EXPECT_NE(r.out.find("a3syn: error:"), std::string::npos) << r.out;
  }
  EXPECT_FALSE(fs::exists(dir / "x.jpg"));
  EXPECT_FALSE(fs::exists(dir / "p.jpg"));
}

TEST_F(FitCli, WrittenRotationsAreAtMostPi) {
  nlohmann::json p = read_json_file(dir / "PLACEMENT.json");
  p["rotation"] = {0, 4.5, 0};  // 4.5 rad about +Y: the same turn as 2 pi - 4.5 about -Y
  write_json_file(dir / "P2.json", p);
  const CommandRun r = run("fit --object example --initial " + (dir / "P2.json").string() +
                           " --targets " + (dir / "TARGETS.json").string() + " -o " +
                           (dir / "RESULT.json").string() + " --no-view-filter --steps 1");
  ASSERT_TRUE(r.rc == 0 || r.rc == 1) << r.out;
  const nlohmann::json res = read_json_file(dir / "RESULT.json");
  const auto norm = [](const nlohmann::json& v) {
    return std::sqrt(v[0].get<double>() * v[0].get<double>() +
                     v[1].get<double>() * v[1].get<double>() +
                     v[2].get<double>() * v[2].get<double>());
  };
  EXPECT_LE(norm(res["global"]["rotation"]), 3.14159266);
  EXPECT_NEAR(res["global"]["rotation"][1].get<double>(), -(2 * 3.14159265358979 - 4.5), 0.05);
  for (const auto& b : res["bones"]) EXPECT_LE(norm(b["rotation"]), 3.14159266);
}

TEST(FitCliSpeed, PrintsMsPerIterationLast) {
  const CommandRun r = run("bench speed fit --object example --iterations 50");
  ASSERT_EQ(r.rc, 0) << r.out;
  const auto last = r.out.rfind("ms_per_iteration ");
  ASSERT_NE(last, std::string::npos) << r.out;
  EXPECT_GT(std::stod(r.out.substr(last + 17)), 0.0);
  EXPECT_EQ(r.out.find('\n', last), r.out.size() - 1);
}

}  // namespace
}  // namespace a3syn
