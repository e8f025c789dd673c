// Regression tests for the findings of the hardening issue (14): each input below crashed,
// hung, read out of bounds or gave a silent wrong answer before its fix. The inputs are built
// here, in code.
#include <gtest/gtest.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <csignal>

#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <functional>
#include <limits>
#include <nlohmann/json.hpp>

#include "../asset/gltf_fixture.h"
#include "../asset/writer_fixtures.h"
#include "a3syn/asset/assimp_reader.h"
#include "a3syn/asset/gltf_reader.h"
#include "a3syn/asset/gltf_writer.h"
#include "a3syn/asset/load.h"
#include "a3syn/core/errors.h"
#include "a3syn/core/file_io.h"
#include "a3syn/core/output_batch.h"
#include "a3syn/core/temp_cleanup.h"
#include "a3syn/optim/articulation.h"
#include "a3syn/optim/targets_io.h"
#include "a3syn/rig/clip_sampling.h"
#include "a3syn/rig/pose.h"
#include "a3syn/rig/rig_checks.h"
#include "a3syn/scene/scene_sdf.h"
#include "a3syn/scene/sdf_io.h"

namespace a3syn {
namespace {

namespace fs = std::filesystem;
using test::TempDir;

template <typename E>
std::string expect_throw(const std::function<void()>& f) {
  try {
    f();
  } catch (const E& e) {
    const std::string what = e.what();
    EXPECT_EQ(what.find('\n'), std::string::npos) << what;
    return what;
  } catch (const std::exception& e) {
    ADD_FAILURE() << "wrong exception type: " << e.what();
    return {};
  }
  ADD_FAILURE() << "no exception";
  return {};
}

TEST(Hardening, NanAnimationTimeIsBadInputNotAnOutOfBoundsRead) {
  const RiggedAsset a = test::two_bone_fixture();
  for (double t : {std::nan(""), std::numeric_limits<double>::infinity(),
                   -std::numeric_limits<double>::infinity()}) {
    const std::string what = expect_throw<InvalidInput>([&] { sample_clip(a, a.clips[0], t); });
    EXPECT_NE(what.find("not finite"), std::string::npos) << what;
  }
  EXPECT_NO_THROW(sample_clip(a, a.clips[0], 1e308));  // finite: holds the last key
}

TEST(Hardening, FifoInputIsBadInputAndDoesNotBlock) {
  TempDir dir;
  const fs::path fifo = dir.path / "model.glb";
  ASSERT_EQ(mkfifo(fifo.c_str(), 0600), 0);
  EXPECT_NE(expect_throw<InvalidInput>([&] { read_file_bytes(fifo); }).find("not a regular file"),
            std::string::npos);
  EXPECT_NE(expect_throw<InvalidInput>([&] { load_asset(fifo); }).find("not a regular file"),
            std::string::npos);
  // `sdf` and `fit` asked whether a scene is a saved grid by opening it: that blocked.
  EXPECT_NE(expect_throw<InvalidInput>([&] { is_scene_sdf_file(fifo); }).find("not a regular file"),
            std::string::npos);
  EXPECT_NE(expect_throw<InvalidInput>([&] { read_file_head(fifo, 8); }).find("not a regular file"),
            std::string::npos);
}

TEST(Hardening, SkinWithMoreJointsThanNodesIsBadInput) {
  // A million joint entries naming the strip's two bones: joints are distinct nodes, so the
  // list cannot be right; it was read whole and walked by every rig check.
  TempDir dir;
  test::GltfFixture f = test::two_joint_strip();
  nlohmann::json d = f.with_data_uri();
  d["skins"][0]["joints"] = std::vector<int>(1000000, 1);
  d["skins"][0].erase("inverseBindMatrices");
  const fs::path path = dir.write("skin.gltf", d.dump());
  const std::string what = expect_throw<InvalidInput>([&] { read_gltf(path); });
  EXPECT_NE(what.find("skin 0 lists 1000000 joints but the file has only 3 nodes"),
            std::string::npos)
      << what;
  EXPECT_NE(what.find(path.string()), std::string::npos) << what;
}

TEST(Hardening, UnseekableRegularFilesAreReadWhole) {
  // /proc files report size 0 and cannot be measured with tellg.
  if (!fs::exists("/proc/self/status")) GTEST_SKIP() << "no /proc on this system";
  const std::string text = read_file_text("/proc/self/status");
  EXPECT_NE(text.find("Name:"), std::string::npos);
}

TEST(Hardening, NumberBeyondDoubleRangeIsBadInputNamingTheFile) {
  TempDir dir;
  const fs::path json = dir.write("targets.json", std::string("{\"x\": 1e400}"));
  EXPECT_NE(expect_throw<InvalidInput>([&] { read_json_file(json); }).find(json.string()),
            std::string::npos);
  test::GltfFixture f = test::two_joint_strip();
  std::string text = f.with_data_uri().dump();
  text.insert(text.rfind('}'), ",\"extras\":{\"big\":1e400}");
  const fs::path gltf = dir.write("big.gltf", text);
  EXPECT_NE(expect_throw<InvalidInput>([&] { read_gltf(gltf); }).find(gltf.string()),
            std::string::npos);
}

TEST(Hardening, IntegersBeyondRangeAreRejectedNotWrapped) {
  TempDir dir;
  for (const char* big : {"18446744073709551615", "1e30", "9223372036854775807", "-1e300"}) {
    test::GltfFixture f = test::two_joint_strip();
    nlohmann::json d = f.with_data_uri();
    std::string text = d.dump();
    // The first accessor's count becomes the huge number (spliced as text: nlohmann would
    // store some of these as doubles).
    const std::string key = "\"count\":";
    const std::size_t at = text.find(key) + key.size();
    const std::size_t end = text.find_first_of(",}", at);
    text.replace(at, end - at, big);
    const fs::path path =
        dir.write(std::string("n") + std::to_string(std::strlen(big)) + ".gltf", text);
    const std::string what = expect_throw<InvalidInput>([&] { read_gltf(path); });
    EXPECT_NE(what.find(path.string()), std::string::npos) << what;
  }
}

TEST(Hardening, WriterRefusesAnAnimatedMatrixItCannotDecompose) {
  RiggedAsset a = test::two_bone_fixture();
  // Node 2 is animated (rotation channel); a zero matrix has no TRS.
  a.nodes[2].has_matrix = true;
  a.nodes[2].matrix = Mat4::Zero();
  TempDir dir;
  const fs::path out = dir.path / "out.glb";
  const std::string what = expect_throw<InvalidInput>([&] { write_gltf(a, out); });
  EXPECT_NE(what.find("no TRS"), std::string::npos) << what;
  EXPECT_FALSE(fs::exists(out));
}

TEST(Hardening, DeepNodeChainsAreCheckedWithoutQuadraticWalks) {
  // A 200000-node chain: the parent walk of every node used to be O(depth^2) (hours); the
  // check must still report the depth.
  RiggedAsset a;
  const int n = 200000;
  a.nodes.resize(n);
  for (int i = 0; i < n; ++i) {
    a.nodes[i].parent = i - 1;
    if (i + 1 < n) a.nodes[i].children = {i + 1};
  }
  a.roots = {0};
  const std::vector<CheckResult> results = check_rig(a);
  bool found = false;
  for (const CheckResult& r : results)
    if (r.name == "hierarchy") {
      found = true;
      EXPECT_NE(r.message.find("depth 200000"), std::string::npos) << r.message;
    }
  EXPECT_TRUE(found);
}

TEST(Hardening, SdfRadiusThatOverflowsIsBadInput) {
  TriangleMesh floor;
  floor.vertices = {Vec3(-1, 0, -1), Vec3(1, 0, -1), Vec3(1, 0, 1), Vec3(-1, 0, 1)};
  floor.triangles = {Vec3i(0, 2, 1), Vec3i(0, 3, 2)};
  SdfOptions o;
  o.around = Vec3::Zero();
  o.radius = 1e308;
  EXPECT_NE(expect_throw<InvalidInput>([&] { sdf_grid_for(floor, o); }).find("not finite"),
            std::string::npos);
}

TEST(Hardening, SavedGridWhoseDimsOverflowIsBadInput) {
  TempDir dir;
  // [2^32, 2^32, 1] claims 2^64 voxels: its product wraps to 0 in 64 bits if multiplied first.
  for (const char* dims :
       {"[2.5, 2, 2]", "[4294967296, 4294967296, 1]", "[4294967296, 4294967296, 4294967296]",
        "[65536, 65536, 65536]", "[1e300, 1, 1]"}) {
    const std::string header =
        std::string("{\"format\":\"a3syn-sdf/1\",\"dtype\":\"float32\",\"dims\":") + dims +
        ",\"origin\":[0,0,0],\"voxel\":0.1}";
    std::vector<std::uint8_t> bytes = {'A', '3', 'S', 'Y', 'N', 'S', 'D', 'F'};
    const std::uint64_t len = header.size();
    for (int i = 0; i < 8; ++i) bytes.push_back(static_cast<std::uint8_t>(len >> (8 * i)));
    bytes.insert(bytes.end(), header.begin(), header.end());
    bytes.resize(bytes.size() + 8 * sizeof(float), 0);
    const fs::path path = dir.write("g.sdf", bytes);
    const std::string what = expect_throw<InvalidInput>([&] { load_scene_sdf(path); });
    EXPECT_NE(what.find(path.string()), std::string::npos) << dims << ": " << what;
  }
}

TEST(Hardening, MillionNodeChainIsBadInputNamingTheLimit) {
  TempDir dir;
  std::string text = "{\"asset\":{\"version\":\"2.0\"},\"nodes\":[";
  const int n = 1000000;
  for (int i = 0; i < n; ++i) {
    text += i + 1 < n ? "{\"children\":[" + std::to_string(i + 1) + "]}," : std::string("{}");
  }
  text += "]}";
  const fs::path path = dir.write("chain.gltf", text);
  const std::string what = expect_throw<InvalidInput>([&] { read_gltf(path); });
  EXPECT_NE(what.find("limit of 200000"), std::string::npos) << what;
  EXPECT_NE(what.find(path.string()), std::string::npos) << what;
}

// The node count before the parse (gltf_reader.cpp) counts the top-level "nodes" array's
// elements only: objects elsewhere, or nested in a node, do not count towards the limit.
TEST(Hardening, NodeLimitCountsOnlyTheNodes) {
  TempDir dir;
  std::string many;
  for (int i = 0; i < 300000; ++i) many += i ? ",{}" : "{}";
  const std::string text = "{\"asset\":{\"version\":\"2.0\"},\"extras\":[" + many +
                           "],\"nodes\":[{\"name\":\"a\",\"extras\":{\"nodes\":[" + many +
                           "]}},{\"name\":\"b\"}]}";
  const fs::path path = dir.write("extras.gltf", text);
  const RiggedAsset a = read_gltf(path);
  ASSERT_EQ(a.nodes.size(), 2u);
  EXPECT_EQ(a.nodes[1].name, "b");
}

TEST(Hardening, AccessorOfTwoToThe31ElementsIsRejectedBeforeAllocating) {
  // 2^31 VEC3 elements would be 48 GiB of doubles: the count must be checked against the
  // bufferView's bytes (or the no-bufferView limit) before anything is allocated.
  TempDir dir;
  for (bool with_view : {true, false}) {
    test::GltfFixture f = test::two_joint_strip();
    nlohmann::json d = f.with_data_uri();
    d["accessors"][0]["count"] = std::int64_t{1} << 31;
    if (!with_view) d["accessors"][0].erase("bufferView");
    const fs::path path = dir.write(with_view ? "view.gltf" : "noview.gltf", d.dump());
    const std::string what = expect_throw<InvalidInput>([&] { read_gltf(path); });
    EXPECT_NE(what.find("accessor 0"), std::string::npos) << what;
    EXPECT_NE(what.find(path.string()), std::string::npos) << what;
  }
}

//! A TARGETS.json of one view with this camera, vertices and bones.
nlohmann::json one_view_targets(const nlohmann::json& camera, const nlohmann::json& vertices,
                                const nlohmann::json& bones) {
  nlohmann::json pixels = nlohmann::json::array();
  for (std::size_t i = 0; i < vertices.size(); ++i) pixels.push_back({1.0, 2.0});
  nlohmann::json v = {{"camera", camera}, {"vertices", vertices}, {"pixels", pixels}};
  if (!bones.is_null()) v["bones"] = bones;
  return {{"format", "a3syn-targets/1"}, {"views", {v}}};
}

nlohmann::json fov_camera() {
  return {
      {"width", 64}, {"height", 48}, {"fov_y_deg", 40}, {"eye", {0, 0, 5}}, {"target", {0, 0, 0}}};
}

TEST(Hardening, TargetsCameraSizeBeyondIntIsBadInput) {
  const RiggedAsset a = test::two_bone_fixture();
  const Articulation model(a, rest_state(a));
  EXPECT_NO_THROW(parse_targets(one_view_targets(fov_camera(), {0}, nullptr), model, "T.json"));
  for (double w : {1e10, 2.5, 0.0, -1.0, 65537.0}) {
    nlohmann::json cam = fov_camera();
    cam["width"] = w;
    const std::string what = expect_throw<InvalidInput>(
        [&] { parse_targets(one_view_targets(cam, {0}, nullptr), model, "T.json"); });
    EXPECT_NE(what.find("\"width\""), std::string::npos) << w << ": " << what;
  }
  for (double fov : {0.0, 180.0, -10.0}) {
    nlohmann::json cam = fov_camera();
    cam["fov_y_deg"] = fov;
    EXPECT_NE(expect_throw<InvalidInput>([&] {
                parse_targets(one_view_targets(cam, {0}, nullptr), model, "T.json");
              }).find("fov_y_deg"),
              std::string::npos);
  }
}

TEST(Hardening, TargetsCameraNearPlaneMustBePositive) {
  const RiggedAsset a = test::two_bone_fixture();
  const Articulation model(a, rest_state(a));
  nlohmann::json cam = camera_to_json(camera_from_fov(64, 48, 40));
  EXPECT_NO_THROW(parse_targets(one_view_targets(cam, {0}, nullptr), model, "T.json"));
  for (double near : {0.0, -0.5}) {
    cam["near"] = near;
    const std::string what = expect_throw<InvalidInput>(
        [&] { parse_targets(one_view_targets(cam, {0}, nullptr), model, "T.json"); });
    EXPECT_NE(what.find("near"), std::string::npos) << what;
  }
}

TEST(Hardening, TargetsIndicesBeyondIntAreRejectedNotWrapped) {
  // get<int> wrapped 4294967296 to 0: bone 0 and vertex 0, and the fit ran on them.
  const RiggedAsset a = test::two_bone_fixture();
  const Articulation model(a, rest_state(a));
  // json::array: a braced {json} copies the value instead of making an array of it.
  const nlohmann::json big = std::uint64_t{4294967296};
  std::string what = expect_throw<InvalidInput>([&] {
    parse_targets(one_view_targets(fov_camera(), {0}, nlohmann::json::array({big})), model,
                  "T.json");
  });
  EXPECT_NE(what.find("bone 4294967296 does not exist"), std::string::npos) << what;
  what = expect_throw<InvalidInput>([&] {
    parse_targets(one_view_targets(fov_camera(), nlohmann::json::array({big}), nullptr), model,
                  "T.json");
  });
  EXPECT_NE(what.find("vertex 4294967296 out of range"), std::string::npos) << what;
  what = expect_throw<InvalidInput>([&] {
    parse_targets(one_view_targets(fov_camera(), {0}, {std::int64_t{-4294967296}}), model,
                  "T.json");
  });
  EXPECT_NE(what.find("does not exist"), std::string::npos) << what;
}

//! Names in dir (hidden temporaries included).
std::vector<std::string> entries(const fs::path& dir) {
  std::vector<std::string> out;
  for (const auto& e : fs::directory_iterator(dir)) out.push_back(e.path().filename().string());
  return out;
}

TEST(Hardening, OutputBatchWritesAllOrNothing) {
  TempDir dir;
  const fs::path blocker = dir.write("BAD", std::string("a file, not a directory"));
  {
    OutputBatch batch;
    write_file_atomic(dir.path / "ok.png", std::string("first output"));
    EXPECT_FALSE(fs::exists(dir.path / "ok.png"));  // staged, not yet in place
    EXPECT_THROW(write_file_atomic(blocker / "x.png", std::string("second")), IoError);
  }  // no commit: the first output's temporary is removed too
  EXPECT_EQ(entries(dir.path), std::vector<std::string>{"BAD"});
  {
    OutputBatch batch;
    write_file_atomic(dir.path / "a.txt", std::string("a"));
    write_file_atomic(dir.path / "b.txt", std::string("b"));
    batch.commit();
  }
  EXPECT_EQ(read_file_text(dir.path / "a.txt"), "a");
  EXPECT_EQ(read_file_text(dir.path / "b.txt"), "b");
  EXPECT_EQ(entries(dir.path).size(), 3u);
  // A destination that is a directory fails the commit before anything is moved.
  fs::create_directories(dir.path / "d.txt");
  {
    OutputBatch batch;
    write_file_atomic(dir.path / "c.txt", std::string("c"));
    write_file_atomic(dir.path / "d.txt", std::string("d"));
    EXPECT_THROW(batch.commit(), IoError);
  }
  EXPECT_FALSE(fs::exists(dir.path / "c.txt"));
  EXPECT_EQ(entries(dir.path).size(), 4u);
}

TEST(Hardening, SigtermRemovesTemporaryFiles) {
  // A child stages an output (its temporary exists) and is killed by SIGTERM mid-command: the
  // handler must unlink the temporary and the child must still die by SIGTERM.
  TempDir dir;
  const pid_t pid = fork();
  ASSERT_GE(pid, 0);
  if (pid == 0) {
    remove_temp_files_on_signals();
    OutputBatch batch;
    write_file_atomic(dir.path / "big.sdf", std::string(1 << 20, 'x'));
    bool tmp_exists = false;
    for (const auto& e : fs::directory_iterator(dir.path))
      tmp_exists = tmp_exists || e.path().filename().string().rfind(".big.sdf.tmp", 0) == 0;
    if (!tmp_exists) _exit(3);
    kill(getpid(), SIGTERM);
    _exit(4);  // not reached: the default action ends the process
  }
  int status = 0;
  ASSERT_EQ(waitpid(pid, &status, 0), pid);
  ASSERT_TRUE(WIFSIGNALED(status)) << "exit " << WEXITSTATUS(status);
  EXPECT_EQ(WTERMSIG(status), SIGTERM);
  EXPECT_TRUE(entries(dir.path).empty()) << entries(dir.path).front();
}

TEST(Hardening, SigtermRemovesARegisteredTemporaryFolderTree) {
  // A run's work folder registered while it holds nothing worth resuming: SIGTERM removes the
  // whole tree (more entries than one read of the folder returns, nested folders, a link that
  // must be removed, not followed), and nothing outside it.
  TempDir dir;
  const fs::path keep = dir.path / "keep";
  fs::create_directories(keep);
  { std::ofstream(keep / "k.txt") << "k"; }
  const pid_t pid = fork();
  ASSERT_GE(pid, 0);
  if (pid == 0) {
    remove_temp_files_on_signals();
    const fs::path work = dir.path / "out.partial";
    fs::create_directories(work / "views" / "a" / "b");
    for (int i = 0; i < 300; ++i)
      std::ofstream(work / "views" / ("view_with_a_long_name_" + std::to_string(i) + ".png")) << i;
    { std::ofstream(work / "views" / "a" / "b" / "deep.json") << "{}"; }
    fs::create_directory_symlink(keep, work / "link_to_keep");
    if (register_temp_dir(work) < 0) _exit(3);
    kill(getpid(), SIGTERM);
    _exit(4);
  }
  int status = 0;
  ASSERT_EQ(waitpid(pid, &status, 0), pid);
  ASSERT_TRUE(WIFSIGNALED(status)) << "exit " << WEXITSTATUS(status);
  EXPECT_EQ(WTERMSIG(status), SIGTERM);
  EXPECT_EQ(entries(dir.path), std::vector<std::string>{"keep"});
  EXPECT_TRUE(fs::exists(keep / "k.txt"));
}

TEST(Hardening, OutputPathsAreCheckedBeforeAnyWork) {
  TempDir dir;
  { std::ofstream(dir.path / "FILE") << "x"; }
  fs::create_directories(dir.path / "DIR");
  const auto message = [](const fs::path& p, OutputKind kind) -> std::string {
    try {
      check_output_path(p, "--flag", kind);
      return "";
    } catch (const InvalidInput& e) {
      return e.what();
    }
  };
  EXPECT_EQ(message(dir.path / "new" / "deeper" / "x.png", OutputKind::file), "");
  EXPECT_EQ(message(dir.path / "FILE", OutputKind::file), "");  // replaced on commit
  EXPECT_EQ(message(dir.path / "DIR", OutputKind::directory), "");
  EXPECT_NE(message(dir.path / "DIR", OutputKind::file).find("is a directory"), std::string::npos);
  EXPECT_NE(message(dir.path / "FILE", OutputKind::directory).find("is not a directory"),
            std::string::npos);
  const std::string in_file = message(dir.path / "FILE" / "x.png", OutputKind::file);
  EXPECT_NE(in_file.find("--flag " + (dir.path / "FILE" / "x.png").string()), std::string::npos)
      << in_file;
  EXPECT_NE(in_file.find((dir.path / "FILE").string() + " is not a directory"), std::string::npos)
      << in_file;
  ASSERT_EQ(mkfifo((dir.path / "fifo").c_str(), 0600), 0);
  EXPECT_NE(message(dir.path / "fifo", OutputKind::file).find("not a regular file"),
            std::string::npos);
  EXPECT_NE(message("", OutputKind::file).find("empty"), std::string::npos);
}

// fuzz_assimp's finding: assimp 5.2's PLY reader read past its buffer (SEGV) on a binary PLY
// whose element count is not a number and whose header never ends; a count of 4e9 vertices
// in a short file made it allocate 48 GB up front. The header is checked before assimp runs.
TEST(Hardening, MalformedPlyHeadersAreRejectedBeforeAssimp) {
  const auto bytes = [](const std::string& s) {
    return std::vector<std::uint8_t>(s.begin(), s.end());
  };
  const auto message = [&](const std::string& ply) -> std::string {
    try {
      read_with_assimp_bytes(bytes(ply), "ply", "bad.ply");
      return "";
    } catch (const InvalidInput& e) {
      return e.what();
    }
  };
  const std::string crash = std::string(
      "ply\nformat binary_little_endian 1.0\nelement tevrex alpha3\nproperty float x\n"
      "property float y\nproperty float zemln\nee\0\0\0\1\0\0\0\2\0\0\0",
      126);
  EXPECT_NE(message(crash).find("bad.ply: PLY header: element 'tevrex' has no count"),
            std::string::npos)
      << message(crash);
  const std::string header =
      "ply\nformat binary_little_endian 1.0\nelement vertex 4000000000\nproperty float x\n"
      "property float y\nproperty float z\nend_header\n";
  EXPECT_NE(message(header + std::string(36, '\0')).find("need at least 48000000000 bytes"),
            std::string::npos);
  EXPECT_NE(
      message("ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\n").find("no end_header"),
      std::string::npos);
  EXPECT_NE(message("ply\nformat ascii 1.0\nelement vertex 1\nproperty quad x\nend_header\n1\n")
                .find("unknown property type 'quad'"),
            std::string::npos);
  // A vertical tab between two properties: assimp's triangulation aborted (fuzz_assimp).
  EXPECT_NE(message("ply\nformat ascii 1.0\nelement vertex 1\nproperty float x\vproperty float "
                    "y\nend_header\n1 2\n")
                .find("a control character in line 4"),
            std::string::npos);
  // A well-formed binary PLY still loads, through memory and through a file.
  std::string good =
      "ply\r\nformat binary_little_endian 1.0\r\nelement vertex 3\r\nproperty float x\r\n"
      "property float y\r\nproperty float z\r\nelement face 1\r\n"
      "property list uchar int vertex_indices\r\nend_header\n";
  const float v[9] = {0, 0, 0, 1, 0, 0, 0, 1, 0};
  good.append(reinterpret_cast<const char*>(v), sizeof v);
  good.push_back(3);
  const int f[3] = {0, 1, 2};
  good.append(reinterpret_cast<const char*>(f), sizeof f);
  EXPECT_EQ(message(good), "");
  TempDir dir;
  write_file_atomic(dir.path / "crash.ply", crash);
  EXPECT_THROW(load_asset(dir.path / "crash.ply"), InvalidInput);
  write_file_atomic(dir.path / "good.ply", good);
  EXPECT_EQ(load_asset(dir.path / "good.ply").meshes.size(), 1u);
}

}  // namespace
}  // namespace a3syn
