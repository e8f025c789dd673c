// glTF writer: structure of the files it writes. Round trips through the reader are in
// gltf_roundtrip_test.cpp, the Khronos validator's verdict in gltf_validator_test.cpp.
#include <gtest/gtest.h>

#include <cstring>
#include <filesystem>
#include <nlohmann/json.hpp>

#include "a3syn/asset/gltf_writer.h"
#include "a3syn/core/errors.h"
#include "a3syn/core/file_io.h"
#include "a3syn/rig/forward_kinematics.h"
#include "a3syn/rig/lbs.h"
#include "writer_fixtures.h"

namespace a3syn {
namespace {

namespace fs = std::filesystem;

fs::path out_dir() {
  const fs::path d = test::binary_dir() / "test_out" / "gltf_writer";
  fs::create_directories(d);
  return d;
}

std::uint32_t u32(const std::vector<std::uint8_t>& b, std::size_t at) {
  std::uint32_t v;
  std::memcpy(&v, b.data() + at, 4);
  return v;
}

//! The JSON and BIN chunks of a GLB, checking the container layout on the way.
struct Glb {
  nlohmann::json doc;
  std::vector<std::uint8_t> bin;
};

Glb split_glb(const fs::path& file) {
  const std::vector<std::uint8_t> b = read_file_bytes(file);
  Glb g;
  EXPECT_GE(b.size(), 20u);
  EXPECT_EQ(u32(b, 0), 0x46546C67u);
  EXPECT_EQ(u32(b, 4), 2u);
  EXPECT_EQ(u32(b, 8), b.size());
  const std::uint32_t json_len = u32(b, 12);
  EXPECT_EQ(json_len % 4, 0u);
  EXPECT_EQ(u32(b, 16), 0x4E4F534Au);
  g.doc = nlohmann::json::parse(b.begin() + 20, b.begin() + 20 + json_len);
  const std::size_t bin_at = 20 + json_len;
  if (bin_at < b.size()) {
    const std::uint32_t bin_len = u32(b, bin_at);
    EXPECT_EQ(bin_len % 4, 0u);
    EXPECT_EQ(u32(b, bin_at + 4), 0x004E4942u);
    EXPECT_EQ(bin_at + 8 + bin_len, b.size());
    g.bin.assign(b.begin() + bin_at + 8, b.begin() + bin_at + 8 + bin_len);
  }
  return g;
}

template <typename T>
std::vector<T> accessor_data(const Glb& g, int accessor) {
  const auto& acc = g.doc["accessors"][accessor];
  const auto& view = g.doc["bufferViews"][acc["bufferView"].get<int>()];
  const std::size_t offset = view.value("byteOffset", 0) + acc.value("byteOffset", 0);
  EXPECT_EQ(offset % 4, 0u);
  std::vector<T> out(view["byteLength"].get<std::size_t>() / sizeof(T));
  std::memcpy(out.data(), g.bin.data() + offset, out.size() * sizeof(T));
  return out;
}

TEST(GltfWriter, FixtureGlbHasAlignedChunks) {
  const RiggedAsset a = test::two_bone_fixture();
  const fs::path file = out_dir() / "fixture.glb";
  write_gltf(a, file);
  const Glb g = split_glb(file);
  EXPECT_EQ(g.doc["asset"]["version"], "2.0");
  EXPECT_EQ(g.doc["nodes"].size(), a.nodes.size());
  EXPECT_EQ(g.doc["skins"][0]["joints"], nlohmann::json({1, 2}));
  EXPECT_EQ(g.doc["animations"][0]["channels"].size(), 4u);
  EXPECT_EQ(g.doc["images"][0]["mimeType"], "image/png");  // encoded from RGBA
}

TEST(GltfWriter, GltfEmbedsTheBufferAsADataUri) {
  const RiggedAsset a = test::two_bone_fixture();
  const fs::path file = out_dir() / "fixture.gltf";
  write_gltf(a, file);
  const nlohmann::json doc = read_json_file(file);
  const std::string uri = doc["buffers"][0]["uri"];
  EXPECT_EQ(uri.rfind("data:application/octet-stream;base64,", 0), 0u);
}

TEST(GltfWriter, WeightsAreRenormalisedUnsignedShortSetsOfFour) {
  RiggedAsset a = test::two_bone_fixture();
  // Drifted rows: the writer must renormalise them.
  for (float& w : a.meshes[0].primitives[0].weights) w *= 1.37f;
  const fs::path file = out_dir() / "weights.glb";
  write_gltf(a, file);
  const Glb g = split_glb(file);
  const auto& attrs = g.doc["meshes"][0]["primitives"][0]["attributes"];
  ASSERT_TRUE(attrs.contains("JOINTS_0"));
  EXPECT_FALSE(attrs.contains("JOINTS_1"));  // three influences, one repeated: one set
  EXPECT_EQ(g.doc["accessors"][attrs["JOINTS_0"].get<int>()]["componentType"], 5123);
  const std::vector<float> w = accessor_data<float>(g, attrs["WEIGHTS_0"]);
  const std::vector<std::uint16_t> j = accessor_data<std::uint16_t>(g, attrs["JOINTS_0"]);
  const std::size_t nv = a.meshes[0].primitives[0].positions.size();
  ASSERT_EQ(w.size(), nv * 4);
  double worst = 0.0;
  for (std::size_t v = 0; v < nv; ++v) {
    double sum = 0.0;
    for (int k = 0; k < 4; ++k) sum += w[v * 4 + k];
    worst = std::max(worst, std::abs(sum - 1.0));
    // Joint 0 appeared twice in the source row; merged, it appears once with weight.
    int zero_count = 0;
    for (int k = 0; k < 4; ++k) zero_count += j[v * 4 + k] == 0 && w[v * 4 + k] > 0;
    EXPECT_LE(zero_count, 1);
  }
  EXPECT_LT(worst, 2e-7);
}

TEST(GltfWriter, PoseComposesAfterRestRotationAndGlobalIsANewRoot) {
  const RiggedAsset a = test::two_bone_fixture();
  GltfWriteOptions opt;
  opt.rotations.assign(a.nodes.size(), Vec3::Zero());
  opt.rotations[2] = Vec3(0.3, -0.2, 0.5);
  Similarity sim;
  sim.translation = Vec3(1, 2, 3);
  sim.rotation = Vec3(0, 0.7, 0);
  sim.log_scale = std::log(1.5);
  opt.global = sim.matrix();
  const fs::path file = out_dir() / "posed.glb";
  write_gltf(a, file, opt);
  const Glb g = split_glb(file);
  const auto& r = g.doc["nodes"][2]["rotation"];
  const Quat written(r[3].get<double>(), r[0].get<double>(), r[1].get<double>(),
                     r[2].get<double>());
  const Quat expected =
      a.nodes[2].rotation * Quat(Eigen::AngleAxisd(rotation_from_axis_angle(opt.rotations[2])));
  EXPECT_LT(written.angularDistance(expected), 1e-12);
  ASSERT_EQ(g.doc["nodes"].size(), a.nodes.size() + 1);
  EXPECT_EQ(g.doc["scenes"][0]["nodes"], nlohmann::json({static_cast<int>(a.nodes.size())}));
  EXPECT_NEAR(g.doc["nodes"].back()["scale"][0].get<double>(), 1.5, 1e-12);
}

TEST(GltfWriter, BakedVerticesBecomeStaticMeshNodes) {
  const RiggedAsset a = test::two_bone_fixture();
  const SkinningData data = prepare_skinning(a);
  Pose pose;
  pose.rotations.assign(a.nodes.size(), Vec3::Zero());
  pose.rotations[1] = Vec3(0, 0, 0.6);
  GltfWriteOptions opt;
  opt.rotations = pose.rotations;
  opt.baked_vertices = skin_asset(a, data, topological_order(a), rest_state(a), pose);
  const fs::path file = out_dir() / "baked.glb";
  write_gltf(a, file, opt);
  const Glb g = split_glb(file);
  ASSERT_EQ(g.doc["nodes"].size(), a.nodes.size() + data.instances.size());
  const int baked_mesh = g.doc["nodes"][a.nodes.size()]["mesh"];
  const int pos = g.doc["meshes"][baked_mesh]["primitives"][0]["attributes"]["POSITION"];
  const std::vector<float> p = accessor_data<float>(g, pos);
  ASSERT_EQ(p.size(), data.instances[0].vertex_count * 3);
  for (std::size_t v = 0; v < data.instances[0].vertex_count; ++v)
    for (int c = 0; c < 3; ++c) EXPECT_NEAR(p[v * 3 + c], opt.baked_vertices[v][c], 1e-6);
}

TEST(GltfWriter, BadRequestsThrowAndWriteNothing) {
  const RiggedAsset a = test::two_bone_fixture();
  const fs::path bad_ext = out_dir() / "fixture.obj";
  EXPECT_THROW(write_gltf(a, bad_ext), InvalidInput);
  EXPECT_FALSE(fs::exists(bad_ext));
  GltfWriteOptions opt;
  opt.rotations.assign(2, Vec3::Zero());
  const fs::path short_pose = out_dir() / "short_pose.glb";
  fs::remove(short_pose);
  try {
    write_gltf(a, short_pose, opt);
    ADD_FAILURE() << "no exception";
  } catch (const InvalidInput& e) {
    EXPECT_NE(std::string(e.what()).find("short_pose.glb"), std::string::npos) << e.what();
  }
  EXPECT_FALSE(fs::exists(short_pose));
  RiggedAsset broken = a;
  broken.meshes[0].primitives[0].joints[0] = 7;  // the skin has two joints
  EXPECT_THROW(write_gltf(broken, short_pose), InvalidInput);
  EXPECT_FALSE(fs::exists(short_pose));
}

// A node kept as a raw matrix (shear) is written as `matrix`; one without shear as TRS.
TEST(GltfWriter, MatrixNodesAreWrittenAsTrsWhenTheyCanBe) {
  RiggedAsset a = test::two_bone_fixture();
  Mat4 shear = Mat4::Identity();
  shear(0, 1) = 0.3;
  shear(1, 3) = 0.5;
  a.nodes[3].has_matrix = true;  // not animated (node 4 is: animated nodes must be TRS)
  a.nodes[3].matrix = shear;
  a.nodes[0].has_matrix = true;
  a.nodes[0].matrix =
      compose_trs(Vec3(1, 2, 3), Quat(Eigen::AngleAxisd(0.4, Vec3::UnitY())), Vec3(2, 2, 2));
  const fs::path file = out_dir() / "matrix_nodes.glb";
  write_gltf(a, file);
  const Glb g = split_glb(file);
  EXPECT_TRUE(g.doc["nodes"][3].contains("matrix"));
  EXPECT_FALSE(g.doc["nodes"][0].contains("matrix"));
  EXPECT_NEAR(g.doc["nodes"][0]["scale"][1].get<double>(), 2.0, 1e-12);
}

}  // namespace
}  // namespace a3syn
