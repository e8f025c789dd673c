// glTF writer round trips through the reader: every shared rig written as GLB reloads to the
// same skinned vertices, at rest, in a clip, and posed (the validator's verdict on the same
// kind of files is gltf_validator_test.cpp).
#include <gtest/gtest.h>

#include <filesystem>
#include <iostream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "a3syn/asset/gltf_reader.h"
#include "a3syn/asset/gltf_writer.h"
#include "a3syn/core/bounding_box.h"
#include "a3syn/examples/example_quadruped.h"
#include "a3syn/rig/clip_sampling.h"
#include "a3syn/rig/forward_kinematics.h"
#include "a3syn/rig/lbs.h"
#include "support/sanitized.h"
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
  EXPECT_EQ(*back.textures[0].rgba, *src.textures[0].rgba);  // PNG encoded by the writer, lossless
  EXPECT_EQ(back.materials[0].double_sided, true);
}

// The built-in example rig (what `a3syn demo` writes) reloads the same way.
TEST(GltfRoundTrip, ExampleQuadrupedReloads) {
  const RiggedAsset src = make_example_quadruped();
  const RoundTrip r = round_trip(src, "example_quadruped");
  EXPECT_LT(r.rest, 1e-5);
  EXPECT_LT(r.clip, 1e-5);
  EXPECT_LT(r.posed, 1e-5);
  std::cout << "[ example ] rest " << r.rest << ", clip '" << r.clip_name << "' " << r.clip
            << ", posed " << r.posed << "\n";
}

TEST(GltfRoundTrip, SharedRigsReloadToTheSameVertices) {
  A3SYN_REQUIRE_SHARED();
  const fs::path dir = test::shared_dir() / "assets" / "rigs";
  std::vector<fs::path> rigs;
  for (const auto& e : fs::directory_iterator(dir))
    if (e.path().extension() == ".glb") rigs.push_back(e.path());
  std::sort(rigs.begin(), rigs.end());
  EXPECT_EQ(rigs.size(), 13u);
  // Sanitized (CI's ASan + UBSan build) all 13 took 113 s: every third there (sorted, so the
  // same five each run: Alpaca, Donkey, Horse, RobotExpressive, Wolf).
  std::vector<fs::path> checked;
  for (std::size_t i = 0; i < rigs.size(); i += test::kSanitized ? 3 : 1)
    checked.push_back(rigs[i]);
  for (const fs::path& rig : checked) {
    SCOPED_TRACE(rig.filename().string());
    const RiggedAsset src = read_gltf(rig);
    const RoundTrip r = round_trip(src, rig.stem().string());
    EXPECT_LT(r.rest, 1e-5);
    EXPECT_LT(r.clip, 1e-5);
    EXPECT_LT(r.posed, 1e-5);
    std::cout << "[ rig ] " << rig.filename().string() << ": rest " << r.rest << ", clip '"
              << r.clip_name << "' " << r.clip << ", posed " << r.posed << " (x bbox diagonal)\n";
  }
}

}  // namespace
}  // namespace a3syn
