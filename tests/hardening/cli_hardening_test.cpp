// Bad numbers on the command line: exit 2, one line naming the flag, nothing written.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <string>

#include "../asset/gltf_fixture.h"

#include "a3syn/asset/gltf_writer.h"
#include "a3syn/examples/example_quadruped.h"
#include "a3syn/examples/example_scene.h"
#include "support/run_cli.h"

namespace fs = std::filesystem;
using a3syn::test::line_count;
using a3syn::test::run_cli;

namespace {

struct Files {
  fs::path dir, object;
  Files() {
    dir = fs::temp_directory_path() / ("a3syn_cli_hardening_" + std::to_string(::getpid()));
    fs::create_directories(dir);
    object = dir / "quadruped.glb";
    a3syn::write_gltf(a3syn::make_example_quadruped(), object);
  }
  ~Files() {
    std::error_code ec;
    fs::remove_all(dir, ec);
  }
};

void expect_bad_input(const std::string& args, const std::string& flag, const fs::path& out) {
  const auto r = run_cli(args);
  EXPECT_EQ(r.exit_code, 2) << args << "\n" << r.err;
  EXPECT_EQ(line_count(r.err), 1) << args << "\n" << r.err;
  EXPECT_EQ(r.err.rfind("a3syn: error: ", 0), 0u) << r.err;
  EXPECT_NE(r.err.find(flag), std::string::npos) << args << "\n" << r.err;
  EXPECT_FALSE(fs::exists(out)) << out;
}

TEST(CliHardening, NonFiniteAndOutOfRangeNumbersAreBadInput) {
  Files f;
  const fs::path out = f.dir / "out.any";
  const std::string obj = "'" + f.object.string() + "'";
  const std::string o = " -o '" + out.string() + "'";
  for (const char* t : {"nan", "inf", "-inf", "-1", "1e308"})
    expect_bad_input("skin " + obj + " --clip walk --time " + t + o, "--time", out);
  for (const char* t : {"nan", "inf"})
    expect_bad_input("render --object " + obj + " --clip walk --time " + t + o, "--time", out);
  expect_bad_input("render --object " + obj + " --image-size 16384" + o, "--image-size", out);
  expect_bad_input("render --object " + obj + " --view 30,100" + o, "--view", out);
  expect_bad_input("render --object " + obj + " --view nan,10" + o, "--view", out);
  expect_bad_input("render --object " + obj + " --background nan,0,0" + o, "--background", out);
  for (const char* v : {"0", "-1", "nan"})
    expect_bad_input("sdf " + obj + " --voxel " + v + o, "--voxel", out);
  expect_bad_input("sdf " + obj + " --around 0,0,0 --radius 1e308" + o, "--radius", out);
  expect_bad_input("sdf " + obj + " --around nan,0,0" + o, "--around", out);
}

TEST(CliHardening, UnknownSubcommandAndParseErrorsAreOneLine) {
  auto r = run_cli("frobnicate");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_EQ(line_count(r.err), 1) << r.err;
  EXPECT_NE(r.err.find("unknown subcommand 'frobnicate'"), std::string::npos) << r.err;
  r = run_cli("inspect --no-such-flag x.glb");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_EQ(line_count(r.err), 1) << r.err;
  EXPECT_EQ(r.err.rfind("a3syn: error: ", 0), 0u) << r.err;
}

TEST(CliHardening, FitCountsAndWeightsAreCapped) {
  // The flags are checked while parsing, before any file is read.
  Files f;
  const fs::path out = f.dir / "result.json";
  const std::string fit =
      "fit --object example --initial P.json --targets T.json -o '" + out.string() + "'";
  for (const char* v : {"100000", "-5"}) expect_bad_input(fit + " --steps " + v, "--steps", out);
  for (const char* v : {"1000000", "-1"})
    expect_bad_input(fit + " --filter-passes " + v, "--filter-passes", out);
  for (const char* v : {"nan", "inf"}) expect_bad_input(fit + " --tau " + v, "--tau", out);
  expect_bad_input(fit + " --lr 1e308", "--lr", out);
  expect_bad_input(fit + " --epsilon inf", "--epsilon", out);
  expect_bad_input(fit + " --lambda-rp nan", "--lambda-rp", out);
}

TEST(CliHardening, CommandsWithSeveralOutputsWriteAllOrNone) {
  Files f;
  const fs::path bad = f.dir / "BAD";
  { std::ofstream(bad) << "a file, so BAD/x.png cannot be created"; }
  const std::string obj = "'" + f.object.string() + "'";
  const fs::path ok = f.dir / "ok.png";
  auto r = run_cli("render --object " + obj + " --size 64 -o '" + ok.string() + "' --mask '" +
                   (bad / "x.png").string() + "'");
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_FALSE(fs::exists(ok));
  r = run_cli("render --object " + obj + " --ring --size 64 --thumb 16 -o '" + ok.string() +
              "' --json '" + (bad / "ring.json").string() + "'");
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_FALSE(fs::exists(ok));
  const fs::path grid = f.dir / "g.sdf";
  r = run_cli("sdf " + obj + " --resolution 8 -o '" + grid.string() + "' --slice-png '" +
              (bad / "s.png").string() + "'");
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_FALSE(fs::exists(grid));
  for (const auto& e : fs::directory_iterator(f.dir))
    EXPECT_EQ(e.path().filename().string().find(".tmp"), std::string::npos) << e.path();
  // And with good paths every output is written.
  const fs::path mask = f.dir / "mask.png";
  r = run_cli("render --object " + obj + " --size 64 -o '" + ok.string() + "' --mask '" +
              mask.string() + "'");
  EXPECT_EQ(r.exit_code, 0) << r.err;
  EXPECT_TRUE(fs::exists(ok));
  EXPECT_TRUE(fs::exists(mask));
}

TEST(CliHardening, ConvertReportsTheNanWeightsItDrops) {
  Files f;
  a3syn::test::GltfFixture g = a3syn::test::two_joint_strip();
  // The weights accessor (3) of the first vertex becomes NaN: `check` FAILs such a rig.
  const int view = g.doc["accessors"][3]["bufferView"].get<int>();
  const float nan = std::nanf("");
  std::memcpy(g.bin.data() + g.doc["bufferViews"][view]["byteOffset"].get<std::size_t>(), &nan,
              sizeof(nan));
  const fs::path in = f.dir / "nan.glb";
  {
    const std::vector<std::uint8_t> bytes = g.glb();
    std::ofstream(in, std::ios::binary)
        .write(reinterpret_cast<const char*>(bytes.data()),
               static_cast<std::streamsize>(bytes.size()));
  }
  const fs::path out = f.dir / "out.glb";
  const auto r = run_cli("convert '" + in.string() + "' -o '" + out.string() + "'");
  EXPECT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.err.find("warning: " + in.string()), std::string::npos) << r.err;
  EXPECT_NE(r.err.find("NaN or infinite"), std::string::npos) << r.err;
}

}  // namespace
