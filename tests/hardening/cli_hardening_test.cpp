// Bad numbers on the command line: exit 2, one line naming the flag, nothing written. Commands
// with several outputs check them all first and write all or none; a killed run leaves its
// earlier output as it was and no temporary behind.
#include <fcntl.h>
#include <gtest/gtest.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <assimp/scene.h>
#include <assimp/Exporter.hpp>
#include <assimp/Importer.hpp>
#include <chrono>
#include <cmath>
#include <csignal>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <map>
#include <string>
#include <thread>

#include "../asset/gltf_fixture.h"

#include "a3syn/asset/gltf_writer.h"
#include "a3syn/core/camera.h"
#include "a3syn/core/file_io.h"
#include "a3syn/examples/example_quadruped.h"
#include "a3syn/examples/example_scene.h"
#include "a3syn/optim/targets_io.h"
#include "a3syn/rig/posed_mesh.h"
#include "support/run_cli.h"
#include "support/shared_data.h"

namespace fs = std::filesystem;
using a3syn::test::cli_path;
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

TEST(CliHardening, FifoAsAnyInputIsBadInputAndDoesNotBlock) {
  // `sdf` and `fit` opened a scene to look for the grid signature and blocked on a FIFO;
  // `check` called a FIFO "file not found".
  const Files f;
  const fs::path fifo = f.dir / "scene.glb";
  ASSERT_EQ(mkfifo(fifo.c_str(), 0600), 0);
  const std::string q = "'" + fifo.string() + "'";
  const fs::path placement = f.dir / "P.json";
  a3syn::write_json_file(placement, {{"scale", 1}, {"yaw_deg", 0}, {"translation", {0, 0, 0}}});
  for (const std::string& args :
       {"inspect " + q, "check " + q, "sdf " + q + " -o '" + (f.dir / "g.sdf").string() + "'",
        "fit --object '" + f.object.string() + "' --initial '" + placement.string() + "' --scene " +
            q + " --targets " + q + " -o '" + (f.dir / "p.json").string() + "'"}) {
    const auto r = run_cli(args);
    EXPECT_EQ(r.exit_code, 2) << args << "\n" << r.err;
    EXPECT_EQ(line_count(r.err), 1) << args << "\n" << r.err;
    EXPECT_NE(r.err.find("not a regular file"), std::string::npos) << args << "\n" << r.err;
  }
  EXPECT_FALSE(fs::exists(f.dir / "g.sdf"));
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

//! Every file under dir (relative path -> bytes).
std::map<std::string, std::string> snapshot(const fs::path& dir) {
  std::map<std::string, std::string> files;
  for (const auto& e : fs::recursive_directory_iterator(dir))
    if (e.is_regular_file())
      files[fs::relative(e.path(), dir).string()] = a3syn::read_file_text(e.path());
  return files;
}

std::vector<fs::path> temporaries(const fs::path& dir) {
  std::vector<fs::path> found;
  for (const auto& e : fs::recursive_directory_iterator(dir))
    if (e.path().filename().string().find(".tmp") != std::string::npos ||
        e.path().filename().string().find(".old") != std::string::npos)
      found.push_back(e.path());
  return found;
}

//! The a3syn executable with args, in the background, output to /dev/null.
pid_t spawn_cli(const std::vector<std::string>& args) {
  const pid_t pid = fork();
  if (pid == 0) {
    const int null = ::open("/dev/null", O_WRONLY);
    ::dup2(null, 1);
    ::dup2(null, 2);
    std::vector<char*> argv{const_cast<char*>(cli_path().c_str())};
    for (const std::string& a : args) argv.push_back(const_cast<char*>(a.c_str()));
    argv.push_back(nullptr);
    ::execv(cli_path().c_str(), argv.data());
    _exit(127);
  }
  return pid;
}

//! Waits until path exists while pid runs; false when pid ended first.
bool appears_while_running(const fs::path& path, pid_t pid) {
  for (;;) {
    if (fs::exists(path)) return true;
    int status = 0;
    if (::waitpid(pid, &status, WNOHANG) == pid) return false;
    std::this_thread::sleep_for(std::chrono::milliseconds(1));
  }
}

TEST(CliHardening, FitChecksEveryOutputFirstAndWritesAllOrNone) {
  Files f;
  const a3syn::RiggedAsset q = a3syn::make_example_quadruped();
  const a3syn::Articulation model(q, a3syn::rest_state(q));
  const std::vector<a3syn::Vec3> V = a3syn::posed_mesh(q, a3syn::rest_state(q)).vertices;
  a3syn::TargetView view;
  view.camera = a3syn::camera_from_fov(128, 128, 40.0);
  a3syn::look_at(view.camera, a3syn::Vec3(0, 1, 4), a3syn::Vec3(0, 0.5, 0));
  for (std::size_t i = 0; i < V.size(); i += 5) {
    a3syn::VertexMatch m;
    m.vertex = static_cast<int>(i);
    m.pixel = a3syn::project(view.camera, V[i]);
    view.matches.push_back(m);
  }
  const fs::path targets = f.dir / "T.json", placement = f.dir / "P.json";
  a3syn::write_json_file(targets, a3syn::targets_to_json({view}, model));
  a3syn::write_json_file(placement, {{"scale", 1}, {"yaw_deg", 0}, {"translation", {0, 0, 0}}});
  const fs::path out = f.dir / "result.json", plot = f.dir / "plot.png", posed = f.dir / "p.glb";
  const std::string fit = "fit --object '" + f.object.string() + "' --initial '" +
                          placement.string() + "' --targets '" + targets.string() +
                          "' --steps 20 -o '" + out.string() + "' ";
  { std::ofstream(f.dir / "BAD") << "a file, so BAD/x cannot be created"; }
  // Each bad output fails before the fit runs, and leaves the good ones unwritten.
  expect_bad_input(fit + "--plot '" + (f.dir / "BAD" / "x.png").string() + "'", "--plot", out);
  expect_bad_input(fit + "--posed '" + (f.dir / "BAD" / "x.glb").string() + "'", "--posed", out);
  expect_bad_input(fit + "--posed '" + (f.dir / "p.obj").string() + "'", "--posed", out);
  fs::create_directories(f.dir / "d.png");
  expect_bad_input(fit + "--plot '" + (f.dir / "d.png").string() + "'", "is a directory", out);
  expect_bad_input(fit + "--posed '" + f.object.string() + "'", "overwrite the input", out);
  EXPECT_TRUE(temporaries(f.dir).empty()) << temporaries(f.dir).front();
  // Good paths: all three.
  const auto r = run_cli(fit + "--plot '" + plot.string() + "' --posed '" + posed.string() + "'");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  for (const fs::path& p : {out, plot, posed}) EXPECT_TRUE(fs::exists(p)) << p;
}

TEST(CliHardening, DemoAndPoseCheckTheOutputDirectoryFirst) {
  Files f;
  { std::ofstream(f.dir / "BAD") << "a file"; }
  expect_bad_input("demo -o '" + (f.dir / "BAD").string() + "'", "is not a directory",
                   f.dir / "BAD.partial");
  expect_bad_input("demo -o '" + (f.dir / "BAD" / "out").string() + "'", "-o",
                   f.dir / "BAD" / "out.partial");
  expect_bad_input("pose --object '" + f.object.string() + "' --scene '" + f.object.string() +
                       "' --prompt sit --at 0,0,0 -o '" + (f.dir / "BAD" / "out").string() + "'",
                   "-o", f.dir / "BAD" / "out.partial");
}

// A run killed mid-way (SIGTERM or Ctrl-C) leaves the earlier output in -o byte for byte, no
// temporary file, and a work folder only when it holds finished stages (the resume point).
TEST(CliHardening, KilledRunLeavesTheEarlierOutputAndNoTemporaries) {
  Files f;
  const fs::path out = f.dir / "out", work = f.dir / "out.partial";
  const std::vector<std::string> small = {
      "--image-size", "96", "--supersample", "1", "--sdf-resolution", "40", "-o", out.string()};
  const auto demo = [&](const std::string& prompt, const std::string& verbosity = "-q") {
    std::vector<std::string> args = {verbosity, "demo", "--prompt", prompt};
    args.insert(args.end(), small.begin(), small.end());
    return args;
  };
  const auto joined = [](const std::vector<std::string>& args) {
    std::string s;
    for (const std::string& a : args) s += "'" + a + "' ";
    return s;
  };
  ASSERT_EQ(run_cli(joined(demo("a dog grazing"))).exit_code, 0);
  const std::map<std::string, std::string> before = snapshot(out);
  ASSERT_GT(before.size(), 10u);

  struct Kill {
    fs::path when;
    int signal;
  };
  for (const Kill& k : {Kill{work / "a3syn-run.json", SIGTERM},
                        Kill{work / "stages" / "stage2_round1.json", SIGINT}}) {
    SCOPED_TRACE(k.when.string());
    const pid_t pid = spawn_cli(demo("a dog walking"));
    ASSERT_TRUE(appears_while_running(k.when, pid)) << "the run ended before " << k.when;
    ::kill(pid, k.signal);
    int status = 0;
    ASSERT_EQ(::waitpid(pid, &status, 0), pid);
    ASSERT_TRUE(WIFSIGNALED(status)) << "exit " << WEXITSTATUS(status);
    EXPECT_EQ(WTERMSIG(status), k.signal);
    EXPECT_EQ(snapshot(out), before);
    const std::vector<fs::path> tmp = temporaries(f.dir);
    EXPECT_TRUE(tmp.empty()) << tmp.front();
    bool finished_stage = false;
    if (fs::exists(work / "stages"))
      for (const auto& e : fs::directory_iterator(work / "stages"))
        finished_stage = finished_stage || e.path().extension() == ".json";
    EXPECT_EQ(fs::exists(work), finished_stage);
  }
  // The second kill left stage 1 and round 1: the same command resumes and replaces the output.
  const auto resumed = run_cli(joined(demo("a dog walking", "-v")));
  ASSERT_EQ(resumed.exit_code, 0) << resumed.err;
  EXPECT_NE(resumed.err.find("resuming: 2 finished stage(s)"), std::string::npos) << resumed.err;
  EXPECT_FALSE(fs::exists(work));
  EXPECT_TRUE(temporaries(f.dir).empty());
  EXPECT_NE(a3syn::read_file_text(out / "result.json").find("a dog walking"), std::string::npos);
}

// render and sdf check every output before reading any input (a missing object is not what
// they report): writable, not a directory, the format's extension, no output the same file as
// another or as an input.
TEST(CliHardening, RenderAndSdfCheckEveryOutputFirst) {
  Files f;
  const std::string missing = "'" + (f.dir / "missing.glb").string() + "'";
  const fs::path ok = f.dir / "ok.png";
  const std::string o = " -o '" + ok.string() + "'";
  const std::string folder = "'" + f.dir.string() + "'";
  expect_bad_input("render --object " + missing + o + " --depth " + folder, "--depth", ok);
  expect_bad_input("render --object " + missing + o + " --vertex-visibility '" +
                       (f.dir / "v.png").string() + "'",
                   "--vertex-visibility", ok);
  expect_bad_input("render --object " + missing + o + " --mask '" + ok.string() + "'",
                   "the same file as -o", ok);
  expect_bad_input("render --object " + missing + " --ring" + o + " --json-out " + folder,
                   "--json-out", ok);
  expect_bad_input("render --object '" + f.object.string() + "' -o '" + f.object.string() + "'",
                   "-o", ok);
  const fs::path grid = f.dir / "g.sdf";
  expect_bad_input("sdf " + missing + " -o '" + (f.dir / "g.grid").string() + "'", ".sdf",
                   f.dir / "g.grid");
  expect_bad_input("sdf " + missing + " -o '" + grid.string() + "' --slice-png " + folder,
                   "--slice-png", grid);
  expect_bad_input(
      "sdf " + missing + " --query '" + grid.string() + "' -o '" + (f.dir / "q.sdf").string() + "'",
      ".json", f.dir / "q.sdf");
  // A grid as the input and as -o: refused, the grid left as it was.
  ASSERT_EQ(run_cli("sdf '" + f.object.string() + "' --resolution 8 -o '" + grid.string() + "'")
                .exit_code,
            0);
  const std::string before = a3syn::test::slurp(grid);
  const auto r = run_cli("sdf '" + grid.string() + "' -o '" + grid.string() + "'");
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_NE(r.err.find("overwrite the input"), std::string::npos) << r.err;
  EXPECT_EQ(a3syn::test::slurp(grid), before);
}

// assimp 5.2 crashes (a SEGV in its FBX importer; a3syn exited 139) on the ASCII FBX its own
// exporter writes of the shared living room. The import runs in a child process
// (asset/assimp_child.h), so the crash is bad input naming the file, for every command that
// loads a model or a scene. (assimp reads out of bounds there: with another heap layout, as
// under AddressSanitizer, it may refuse the file instead of crashing; that is bad input too.)
TEST(CliHardening, AssimpCrashingOnAFileIsBadInputNamingIt) {
  A3SYN_REQUIRE_SHARED("assets/scenes/living_room.glb");
  Files f;
  Assimp::Importer importer;
  const aiScene* scene = importer.ReadFile(
      (a3syn::test::shared_dir() / "assets" / "scenes" / "living_room.glb").string(), 0);
  ASSERT_NE(scene, nullptr) << importer.GetErrorString();
  const fs::path fbx = f.dir / "living_room.fbx";
  Assimp::Exporter exporter;
  ASSERT_EQ(exporter.Export(scene, "fbxa", fbx.string()), AI_SUCCESS) << exporter.GetErrorString();
  for (const std::string& args :
       {"inspect '" + fbx.string() + "'",
        "sdf '" + fbx.string() + "' -o '" + (f.dir / "g.sdf").string() + "'"}) {
    const auto r = run_cli(args);
    EXPECT_EQ(r.exit_code, 2) << args << "\n" << r.err;
    EXPECT_EQ(line_count(r.err), 1) << args << "\n" << r.err;
    // "(signal 11)"; "(exit status 1)" under AddressSanitizer, which reports assimp's double
    // free there and exits.
    const bool crashed =
        r.err.rfind("a3syn: error: assimp crashed reading " + fbx.string() + " (", 0) == 0;
    const bool refused =
        r.err.rfind("a3syn: error: " + fbx.string() + ": assimp cannot import it", 0) == 0;
    EXPECT_TRUE(crashed || refused) << args << "\n" << r.err;
  }
  EXPECT_FALSE(fs::exists(f.dir / "g.sdf"));
}

}  // namespace
