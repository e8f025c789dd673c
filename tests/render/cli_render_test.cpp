// `a3syn render` and `a3syn bench speed raster` as a user runs them.
#include <gtest/gtest.h>

#include <filesystem>
#include <nlohmann/json.hpp>
#include <sstream>

#include "a3syn/core/file_io.h"
#include "a3syn/core/png_io.h"
#include "support/run_cli.h"
#include "support/shared_data.h"

namespace a3syn {
namespace {

namespace fs = std::filesystem;

fs::path out_dir() {
  const fs::path d = test::binary_dir() / "render_cli_test";
  fs::create_directories(d);
  return d;
}

std::string q(const fs::path& p) { return "'" + p.string() + "'"; }

TEST(RenderCli, Help) {
  const test::CliResult r = test::run_cli("render --help");
  EXPECT_EQ(r.exit_code, 0);
  EXPECT_NE(r.out.find("--ring"), std::string::npos);
  EXPECT_NE(r.out.find("--case"), std::string::npos);
  const test::CliResult b = test::run_cli("bench speed raster --help");
  EXPECT_EQ(b.exit_code, 0);
  EXPECT_NE(b.out.find("--views"), std::string::npos);
}

TEST(RenderCli, BadInputIsOneLineAndWritesNothing) {
  const fs::path out = out_dir() / "bad.png";
  fs::remove(out);
  const test::CliResult missing = test::run_cli("render --object /nonexistent/a.glb -o " + q(out));
  EXPECT_EQ(missing.exit_code, 2);
  EXPECT_EQ(test::line_count(missing.err), 1) << missing.err;
  EXPECT_FALSE(fs::exists(out));
  A3SYN_REQUIRE_SHARED();
  const std::string shiba = q(test::shared_dir() / "assets/rigs/ShibaInu.glb");
  for (const std::string& args :
       {std::string("--image-size 0"), std::string("--size 0"), std::string("--view 10"),
        std::string("--clip NoSuchClip"),
        std::string("--case /nonexistent.json --root / --id x --case-pose target")}) {
    const test::CliResult r =
        test::run_cli("render --object " + shiba + " " + args + " -o " + q(out));
    EXPECT_EQ(r.exit_code, 2) << args << ": " << r.err;
    EXPECT_EQ(test::line_count(r.err), 1) << args << ": " << r.err;
    EXPECT_FALSE(fs::exists(out)) << args;
  }
}

TEST(RenderCli, SingleViewLayers) {
  A3SYN_REQUIRE_SHARED();
  const fs::path d = out_dir();
  const test::CliResult r = test::run_cli(
      "-q render --case " + q(test::shared_dir() / "benchmark/cases.json") + " --root " +
      q(test::shared_dir()) + " --id kfox_chair_stand --case-pose target --image-size 96 -o " +
      q(d / "view.png") + " --mask " + q(d / "mask.png") + " --object-mask " +
      q(d / "object_mask.png") + " --dilated-mask " + q(d / "dilated.png") + " --depth " +
      q(d / "depth.png") + " --vertex-visibility " + q(d / "vis.json"));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const Image rgb = read_png(d / "view.png"), mask = read_png(d / "mask.png"),
              obj = read_png(d / "object_mask.png"), dil = read_png(d / "dilated.png");
  EXPECT_EQ(rgb.width, 96);
  EXPECT_EQ(rgb.channels, 3);
  int nm = 0, no = 0, nd = 0;
  for (std::size_t i = 0; i < mask.data.size(); ++i) {
    nm += mask.data[i] > 0;
    no += obj.data[i] > 0;
    nd += dil.data[i] > 0;
    EXPECT_TRUE(!mask.data[i] || obj.data[i]);  // visible object pixels are object pixels
    EXPECT_TRUE(!obj.data[i] || dil.data[i]);   // dilation covers the object
  }
  EXPECT_GT(nm, 100);
  EXPECT_GE(no, nm);
  EXPECT_GT(nd, no);
  const nlohmann::json vis = read_json_file(d / "vis.json");
  EXPECT_GT(vis["visible_count"].get<int>(), 0);
  EXPECT_LT(vis["visible_count"].get<int>(), vis["count"].get<int>());
}

TEST(RenderCli, RingSheetAndJson) {
  A3SYN_REQUIRE_SHARED();
  const fs::path d = out_dir();
  const test::CliResult r = test::run_cli(
      "-q render --case " + q(test::shared_dir() / "benchmark/cases.json") + " --root " +
      q(test::shared_dir()) +
      " --id shiba_fence_jump --case-pose initial --ring --image-size 64 --thumb 32 -o " +
      q(d / "ring.png"));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const Image sheet = read_png(d / "ring.png");
  // 20 x 5 thumbnails with labels around them, the stage-1 view framed red, stage 2 blue.
  EXPECT_GT(sheet.width, 20 * 32);
  EXPECT_GT(sheet.height, 5 * 32);
  int red = 0, blue = 0;
  for (int y = 0; y < sheet.height; ++y)
    for (int x = 0; x < sheet.width; ++x) {
      const int c[3] = {sheet.at(x, y, 0), sheet.at(x, y, 1), sheet.at(x, y, 2)};
      red += c[0] == 220 && c[1] == 30 && c[2] == 30;
      blue += c[0] == 30 && c[1] == 90 && c[2] == 220;
    }
  EXPECT_GE(red, 2 * 32 * 4) << "no red frame around the stage-1 view";
  EXPECT_GE(blue, 2 * 4 * 32 * 3) << "no blue frames around the stage-2 views";
  const nlohmann::json j = read_json_file(d / "ring.json");
  ASSERT_EQ(j["views"].size(), 100u);
  for (const auto& v : j["views"])
    EXPECT_NEAR(v["visibility"].get<double>() + v["occlusion"].get<double>(), 1.0, 1e-12);
  EXPECT_EQ(j["stage2_views"].size(), 4u);
  const int k0 = j["stage1_view"].get<int>();
  EXPECT_GT(j["views"][k0]["object_pixels"].get<int>(), 0);
}

TEST(RenderCli, BenchPrintsSecondsLast) {
  A3SYN_REQUIRE_SHARED();
  const test::CliResult r = test::run_cli(
      "bench speed raster --scene " + q(test::shared_dir() / "assets/scenes/chair.glb") +
      " --object " + q(test::shared_dir() / "assets/rigs/KhronosFox.glb") +
      " --scale 0.005817 --views 7 --image-size 64 --repeat 1");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const std::string last = r.out.substr(r.out.rfind("seconds "));
  EXPECT_EQ(last.back(), '\n');
  EXPECT_GT(std::stod(last.substr(8)), 0.0);
}

TEST(RenderCli, BenchCaseSplitsGeometryFromModelCalls) {
  A3SYN_REQUIRE_SHARED("benchmark/cases.json", "assets/rigs/KhronosFox.glb",
                       "assets/scenes/chair.glb");
  const fs::path out = out_dir() / "bench_case";
  const test::CliResult r =
      test::run_cli("bench speed case --case " + q(test::shared_dir() / "benchmark/cases.json") +
                    " --root " + q(test::shared_dir()) + " --id kfox_chair_stand -o " + q(out));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  // One row for the case: geometric wall and CPU, sdf, sdf bricks computed inside the model
  // calls, outputs, model wall and CPU, load.
  const std::size_t row = r.out.find("\nkfox_chair_stand ");
  ASSERT_NE(row, std::string::npos) << r.out;
  std::istringstream cols(r.out.substr(row + 1));
  std::string id;
  double v[8];
  cols >> id;
  for (double& x : v) ASSERT_TRUE(cols >> x) << r.out;
  EXPECT_GT(v[0], v[2] + v[3]);  // geometric work includes the SDF, also its lazy part
  EXPECT_GE(v[3], 0.0);
  EXPECT_GT(v[5], 0.0);  // the clip source's search and renders are counted apart
  EXPECT_TRUE(fs::exists(out / "kfox_chair_stand" / "timings.json"));
  const std::string last = r.out.substr(r.out.rfind("seconds "));
  EXPECT_EQ(last.back(), '\n');
  EXPECT_NEAR(std::stod(last.substr(8)), v[0], 1e-3);
}

}  // namespace
}  // namespace a3syn
