// glTF writer round trips through the reader: every shared rig written as GLB passes the
// Khronos validator and reloads to the same skinned vertices, at rest, in a clip, and posed.
#include <gtest/gtest.h>

#include <filesystem>
#include <iostream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "a3syn/core/bounding_box.h"
#include "a3syn/examples/example_quadruped.h"
#include "a3syn/asset/gltf_reader.h"
#include "a3syn/asset/gltf_writer.h"
#include "a3syn/rig/clip_sampling.h"
#include "a3syn/rig/forward_kinematics.h"
#include "a3syn/rig/lbs.h"
#include "writer_fixtures.h"

namespace a3syn {
namespace {

namespace fs = std::filesystem;

fs::path out_dir() {
  const fs::path d = test::binary_dir() / "test_out" / "gltf_roundtrip";
  fs::create_directories(d);
  return d;
}

std::vector<Vec3> skin(const RiggedAsset& a, const RigState& state, const Pose& pose = {}) {
  return skin_asset(a, prepare_skinning(a), topological_order(a), state, pose);
}

//! Largest vertex distance over the bounding-box diagonal of the expected vertices.
double relative_error(const std::vector<Vec3>& got, const std::vector<Vec3>& want) {
  EXPECT_EQ(got.size(), want.size());
  if (got.size() != want.size()) return 1e9;
  double worst = 0.0;
  for (std::size_t i = 0; i < got.size(); ++i) worst = std::max(worst, (got[i] - want[i]).norm());
  return worst / std::max(bbox_diagonal(want), 1e-12);
}

//! Deterministic articulation of every node (about 0.3 rad), the "posed write" of the tests.
std::vector<Vec3> test_rotations(std::size_t n) {
  std::vector<Vec3> r(n);
  for (std::size_t i = 0; i < n; ++i)
    r[i] = 0.3 * Vec3(std::sin(1.3 * i + 0.1), std::cos(0.7 * i + 0.4), std::sin(2.1 * i + 1.0))
                     .normalized();
  return r;
}

struct RoundTrip {
  double rest = 0, clip = 0, posed = 0;
  std::string clip_name;
};

RoundTrip round_trip(const RiggedAsset& src, const std::string& stem) {
  RoundTrip r;
  const fs::path file = out_dir() / (stem + ".glb");
  write_gltf(src, file);
  const RiggedAsset back = read_gltf(file);
  r.rest = relative_error(skin(back, rest_state(back)), skin(src, rest_state(src)));
  if (!src.clips.empty()) {
    const Clip& clip = src.clips[0];
    r.clip_name = clip.name;
    const double t = 0.37 * clip.duration;
    const int bi = back.find_clip(clip.name);
    EXPECT_GE(bi, 0) << stem << ": clip " << clip.name << " lost";
    if (bi >= 0)
      r.clip = relative_error(skin(back, sample_clip(back, back.clips[bi], t)),
                              skin(src, sample_clip(src, clip, t)));
  }
  // Posed write: the pose becomes node rotations and the global a new root; the reloaded
  // file at its own rest state must reproduce the posed vertices.
  Pose pose;
  pose.rotations = test_rotations(src.nodes.size());
  pose.global = Similarity::from_yaw(1.7, 35.0, Vec3(0.5, -1.0, 2.0));
  GltfWriteOptions opt;
  opt.rotations = pose.rotations;
  opt.global = pose.global.matrix();
  const fs::path posed_file = out_dir() / (stem + "_posed.glb");
  write_gltf(src, posed_file, opt);
  const RiggedAsset posed = read_gltf(posed_file);
  r.posed = relative_error(skin(posed, rest_state(posed)), skin(src, rest_state(src), pose));
  return r;
}

TEST(GltfRoundTrip, FixtureReloadsToTheSameVertices) {
  const RoundTrip r = round_trip(test::two_bone_fixture(), "fixture");
  EXPECT_LT(r.rest, 1e-5);
  EXPECT_LT(r.clip, 1e-5);
  EXPECT_LT(r.posed, 1e-5);
  // The .gltf form (buffer as a data URI) reloads the same way.
  const RiggedAsset src = test::two_bone_fixture();
  const fs::path file = out_dir() / "fixture.gltf";
  write_gltf(src, file);
  const RiggedAsset back = read_gltf(file);
  EXPECT_LT(relative_error(skin(back, rest_state(back)), skin(src, rest_state(src))), 1e-5);
  ASSERT_EQ(back.textures.size(), 1u);
  EXPECT_EQ(back.textures[0].rgba, src.textures[0].rgba);  // PNG encoded by the writer, lossless
  EXPECT_EQ(back.materials[0].double_sided, true);
}

// The built-in example rig (what `a3syn demo` writes) validates and reloads the same way.
TEST(GltfRoundTrip, ExampleQuadrupedValidatesAndReloads) {
  const RiggedAsset src = make_example_quadruped();
  const RoundTrip r = round_trip(src, "example_quadruped");
  EXPECT_LT(r.rest, 1e-5);
  EXPECT_LT(r.clip, 1e-5);
  EXPECT_LT(r.posed, 1e-5);
  std::cout << "[ example ] rest " << r.rest << ", clip '" << r.clip_name << "' " << r.clip
            << ", posed " << r.posed << "\n";
  const std::vector<fs::path> files = {out_dir() / "example_quadruped.glb",
                                       out_dir() / "example_quadruped_posed.glb"};
  const test::ValidatorResult v = test::run_gltf_validator(files);
  if (!v.available) GTEST_SKIP() << v.reason << " (vertex round trips were checked)";
  EXPECT_EQ(v.exit_code, 0) << v.output;
  std::istringstream out(v.output);
  std::string line;
  int files_seen = 0;
  while (std::getline(out, line)) {
    const auto j = nlohmann::json::parse(line, nullptr, false);
    ASSERT_FALSE(j.is_discarded()) << v.output;
    EXPECT_EQ(j["errors"], 0) << line;
    ++files_seen;
  }
  EXPECT_EQ(files_seen, 2) << v.output;
}

TEST(GltfRoundTrip, SharedRigsValidateAndReloadToTheSameVertices) {
  A3SYN_REQUIRE_SHARED();
  const fs::path dir = test::shared_dir() / "assets" / "rigs";
  std::vector<fs::path> rigs;
  for (const auto& e : fs::directory_iterator(dir))
    if (e.path().extension() == ".glb") rigs.push_back(e.path());
  std::sort(rigs.begin(), rigs.end());
  EXPECT_EQ(rigs.size(), 13u);
  std::vector<fs::path> written;
  std::vector<std::string> lines;
  for (const fs::path& rig : rigs) {
    SCOPED_TRACE(rig.filename().string());
    const RiggedAsset src = read_gltf(rig);
    const RoundTrip r = round_trip(src, rig.stem().string());
    EXPECT_LT(r.rest, 1e-5);
    EXPECT_LT(r.clip, 1e-5);
    EXPECT_LT(r.posed, 1e-5);
    written.push_back(out_dir() / (rig.stem().string() + ".glb"));
    written.push_back(out_dir() / (rig.stem().string() + "_posed.glb"));
    std::ostringstream line;
    line << rig.filename().string() << ": rest " << r.rest << ", clip '" << r.clip_name << "' "
         << r.clip << ", posed " << r.posed << " (x bbox diagonal)";
    lines.push_back(line.str());
  }
  // One validator process for all files (node's start-up dominates otherwise).
  const test::ValidatorResult v = test::run_gltf_validator(written);
  std::istringstream out(v.output);
  std::string json_line;
  std::size_t i = 0;
  while (v.available && std::getline(out, json_line)) {
    const auto j = nlohmann::json::parse(json_line, nullptr, false);
    ASSERT_FALSE(j.is_discarded()) << v.output;
    ASSERT_LT(i, written.size());
    EXPECT_EQ(j["file"], written[i].string());
    EXPECT_EQ(j["errors"], 0) << json_line;
    lines[i / 2] += (i % 2 ? ", posed file: " : "; validator: ") +
                    std::to_string(j["errors"].get<int>()) + " errors, " +
                    std::to_string(j["warnings"].get<int>()) + " warnings";
    ++i;
  }
  for (const std::string& l : lines) std::cout << "[ rig ] " << l << "\n";
  if (!v.available) GTEST_SKIP() << v.reason << " (vertex round trips were checked)";
  EXPECT_EQ(i, written.size()) << v.output;
  EXPECT_EQ(v.exit_code, 0) << v.output;
}

}  // namespace
}  // namespace a3syn
