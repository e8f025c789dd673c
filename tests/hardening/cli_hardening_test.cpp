// Bad numbers on the command line: exit 2, one line naming the flag, nothing written.
#include <gtest/gtest.h>

#include <filesystem>
#include <string>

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

}  // namespace
