// The Khronos glTF validator's verdict on what the writer produces: the in-code fixture in
// each writer mode, the example quadruped and the shared rigs, at rest and posed. Only these
// tests need the validator (scripts/setup.sh installs it) and skip, with the reason, without
// it; the writer and round-trip tests check structure and vertices on their own.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <sstream>

#include "a3syn/asset/gltf_reader.h"
#include "a3syn/asset/gltf_writer.h"
#include "a3syn/core/file_io.h"
#include "a3syn/examples/example_quadruped.h"
#include "a3syn/rig/forward_kinematics.h"
#include "a3syn/rig/lbs.h"
#include "support/shared_data.h"
#include "writer_fixtures.h"

namespace a3syn {
namespace {

namespace fs = std::filesystem;

fs::path out_dir() {
  const fs::path d = test::binary_dir() / "test_out" / "gltf_validator";
  fs::create_directories(d);
  return d;
}

//! Validates all files in one node process (its start-up dominates) and expects no errors.
void expect_no_errors(const std::vector<fs::path>& files) {
  const test::ValidatorResult v = test::run_gltf_validator(files);
  if (!v.available) GTEST_SKIP() << v.reason;
  EXPECT_EQ(v.exit_code, 0) << v.output;
  std::istringstream out(v.output);
  std::string line;
  std::size_t i = 0;
  while (std::getline(out, line)) {
    const auto j = nlohmann::json::parse(line, nullptr, false);
    ASSERT_FALSE(j.is_discarded()) << v.output;
    ASSERT_LT(i, files.size()) << v.output;
    EXPECT_EQ(j["file"], files[i].string());
    EXPECT_EQ(j["errors"], 0) << line;
    ++i;
  }
  EXPECT_EQ(i, files.size()) << v.output;
}

//! Rest and posed GLBs of an asset (the pose: node rotations and a new global root).
std::vector<fs::path> write_rest_and_posed(const RiggedAsset& a, const std::string& stem) {
  const fs::path rest = out_dir() / (stem + ".glb"), posed = out_dir() / (stem + "_posed.glb");
  write_gltf(a, rest);
  GltfWriteOptions opt;
  opt.rotations.resize(a.nodes.size());
  for (std::size_t i = 0; i < a.nodes.size(); ++i)
    opt.rotations[i] = 0.3 * Vec3(std::sin(1.3 * i + 0.1), std::cos(0.7 * i), 0.5).normalized();
  opt.global = Similarity::from_yaw(1.7, 35.0, Vec3(0.5, -1.0, 2.0)).matrix();
  write_gltf(a, posed, opt);
  return {rest, posed};
}

TEST(GltfValidator, FixtureInEveryWriterModeHasNoErrors) {
  const RiggedAsset a = test::two_bone_fixture();
  std::vector<fs::path> files = write_rest_and_posed(a, "fixture");
  files.push_back(out_dir() / "fixture.gltf");  // buffer as a data URI
  write_gltf(a, files.back());
  RiggedAsset drifted = a;  // weights the writer must renormalise
  for (float& w : drifted.meshes[0].primitives[0].weights) w *= 1.37f;
  files.push_back(out_dir() / "weights.glb");
  write_gltf(drifted, files.back());
  GltfWriteOptions baked;  // posed copy of the meshes as static nodes
  Pose pose;
  pose.rotations.assign(a.nodes.size(), Vec3::Zero());
  pose.rotations[1] = Vec3(0, 0, 0.6);
  baked.rotations = pose.rotations;
  baked.baked_vertices =
      skin_asset(a, prepare_skinning(a), topological_order(a), rest_state(a), pose);
  files.push_back(out_dir() / "baked.glb");
  write_gltf(a, files.back(), baked);
  // A raw matrix the writer decomposes into TRS. (A sheared one it keeps as `matrix`, which
  // the validator rejects as NODE_MATRIX_NON_TRS: glTF has no shear.)
  RiggedAsset matrices = a;
  matrices.nodes[0].has_matrix = true;
  matrices.nodes[0].matrix =
      compose_trs(Vec3(1, 2, 3), Quat(Eigen::AngleAxisd(0.4, Vec3::UnitY())), Vec3(2, 2, 2));
  files.push_back(out_dir() / "matrix_nodes.glb");
  write_gltf(matrices, files.back());
  expect_no_errors(files);
}

TEST(GltfValidator, ExampleQuadrupedHasNoErrors) {
  expect_no_errors(write_rest_and_posed(make_example_quadruped(), "example_quadruped"));
}

TEST(GltfValidator, SharedRigsRewrittenHaveNoErrors) {
  A3SYN_REQUIRE_SHARED();
  std::vector<fs::path> files;
  for (const auto& e : fs::directory_iterator(test::shared_dir() / "assets" / "rigs"))
    if (e.path().extension() == ".glb")
      for (const fs::path& f : write_rest_and_posed(read_gltf(e.path()), e.path().stem().string()))
        files.push_back(f);
  ASSERT_EQ(files.size(), 26u);
  expect_no_errors(files);
}

// The zero-error verdicts above mean something only if the validator sees broken weights.
TEST(GltfValidator, RejectsADenormalisedWeight) {
  const fs::path file = out_dir() / "corrupt.glb";
  write_gltf(test::two_bone_fixture(), file);
  std::vector<std::uint8_t> bytes = read_file_bytes(file);
  auto u32 = [&](std::size_t at) {
    std::uint32_t v;
    std::memcpy(&v, bytes.data() + at, 4);
    return v;
  };
  const std::uint32_t json_len = u32(12);
  const auto doc = nlohmann::json::parse(bytes.begin() + 20, bytes.begin() + 20 + json_len);
  const int acc = doc["meshes"][0]["primitives"][0]["attributes"]["WEIGHTS_0"];
  const auto& view = doc["bufferViews"][doc["accessors"][acc]["bufferView"].get<int>()];
  const float bad = 0.25f;
  std::memcpy(bytes.data() + 20 + json_len + 8 + view.value("byteOffset", 0), &bad, 4);
  write_file_atomic(file, bytes.data(), bytes.size());
  const test::ValidatorResult r = test::run_gltf_validator(file);
  if (!r.available) GTEST_SKIP() << r.reason;
  EXPECT_EQ(r.exit_code, 1) << r.output;
  EXPECT_NE(r.output.find("ACCESSOR_WEIGHTS_NON_NORMALIZED"), std::string::npos) << r.output;
}

}  // namespace
}  // namespace a3syn
