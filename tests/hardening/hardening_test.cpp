// Regression tests for the findings of the hardening issue (14): each input below crashed,
// hung, read out of bounds or gave a silent wrong answer before its fix. The inputs are built
// here, in code.
#include <gtest/gtest.h>
#include <sys/stat.h>

#include <cmath>
#include <cstring>
#include <filesystem>
#include <functional>
#include <limits>
#include <nlohmann/json.hpp>

#include "../asset/gltf_fixture.h"
#include "../asset/writer_fixtures.h"
#include "a3syn/asset/gltf_reader.h"
#include "a3syn/asset/gltf_writer.h"
#include "a3syn/asset/load.h"
#include "a3syn/core/errors.h"
#include "a3syn/core/file_io.h"
#include "a3syn/rig/clip_sampling.h"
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
  for (const char* dims : {"[2.5, 2, 2]", "[4294967296, 4294967296, 4294967296]",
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

}  // namespace
}  // namespace a3syn
