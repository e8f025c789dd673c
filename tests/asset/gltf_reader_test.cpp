// glTF reader on hand-built files (every feature the reader claims) and on the shared rigs.
#include "a3syn/asset/gltf_reader.h"

#include <gtest/gtest.h>

#include <cmath>
#include <map>

#include "a3syn/asset/load.h"
#include "a3syn/rig/clip_sampling.h"
#include "a3syn/rig/forward_kinematics.h"
#include "a3syn/rig/lbs.h"
#include "gltf_fixture.h"
#include "support/shared_data.h"

namespace a3syn {
namespace {

using test::GltfFixture;
using test::kFloat;
using test::kUByte;
using test::kUShort;
using test::TempDir;

RiggedAsset load_json(const TempDir& dir, const nlohmann::json& doc,
                      const std::string& name = "a.gltf") {
  return read_gltf(dir.write(name, doc.dump()));
}

void expect_strip(const RiggedAsset& a) {
  ASSERT_EQ(a.meshes.size(), 1u);
  const Primitive& p = a.meshes[0].primitives.at(0);
  ASSERT_EQ(p.positions.size(), 4u);
  EXPECT_EQ(p.positions[3], Vec3(1, 1, 0));
  ASSERT_EQ(p.triangles.size(), 2u);
  EXPECT_EQ(p.triangles[1], Vec3i(2, 1, 3));
  EXPECT_EQ(p.influences_per_vertex, 4);
  EXPECT_EQ(p.joints[8], 1);
  EXPECT_EQ(p.weights[8], 1.0f);
  ASSERT_EQ(a.skins.size(), 1u);
  EXPECT_EQ(a.skins[0].joints, (std::vector<int>{1, 2}));
  EXPECT_EQ(a.skins[0].skeleton, 1);
  EXPECT_DOUBLE_EQ(a.skins[0].inverse_bind[1](1, 3), -1.0);
  ASSERT_EQ(a.nodes.size(), 3u);
  EXPECT_EQ(a.nodes[2].parent, 1);
  EXPECT_EQ(a.nodes[1].children, (std::vector<int>{2}));
  EXPECT_EQ(a.roots, (std::vector<int>{0, 1}));
  EXPECT_TRUE(a.warnings.empty()) << a.warnings.front();
}

TEST(GltfReader, DataUriBuffer) {
  TempDir dir;
  expect_strip(load_json(dir, test::two_joint_strip().with_data_uri()));
}

TEST(GltfReader, ExternalBinWithEscapedName) {
  TempDir dir;
  GltfFixture f = test::two_joint_strip();
  nlohmann::json d = f.doc;
  d["buffers"] = {{{"byteLength", f.bin.size()}, {"uri", "my%20data.bin"}}};
  dir.write("my data.bin", f.bin);
  const RiggedAsset a = load_json(dir, d);
  expect_strip(a);
  EXPECT_EQ(a.source, dir.path / "a.gltf");
}

TEST(GltfReader, GlbAndLoadAssetDispatch) {
  TempDir dir;
  const auto path = dir.write("strip.glb", test::two_joint_strip().glb());
  expect_strip(read_gltf(path));
  expect_strip(load_asset(path));
  // Content decides over the extension: a GLB named .bin still loads.
  expect_strip(load_asset(dir.write("strip.bin", test::two_joint_strip().glb())));
}

TEST(GltfReader, NormalizedIntegerWeightsStoredAsIs) {
  TempDir dir;
  GltfFixture f;
  const int pos = f.floats({0, 0, 0, 1, 0, 0, 0, 1, 0}, "VEC3");
  const int j =
      f.accessor(std::vector<std::uint8_t>{0, 1, 0, 0, 0, 1, 0, 0, 1, 0, 0, 0}, kUByte, "VEC4");
  // ubyte: 255 -> 1; 100 + 100 sums to 200/255 and must NOT be renormalised by the reader.
  const int wb = f.accessor(std::vector<std::uint8_t>{255, 0, 0, 0, 100, 100, 0, 0, 0, 51, 0, 0},
                            kUByte, "VEC4", true);
  const int ws = f.accessor(std::vector<std::uint16_t>{65535, 0, 0, 0, 32768, 0, 0, 0, 0, 0, 0, 0},
                            kUShort, "VEC4", true);
  f.doc["meshes"] = {
      {{"primitives",
        {{{"attributes", {{"POSITION", pos}, {"JOINTS_0", j}, {"WEIGHTS_0", wb}}}},
         {{"attributes", {{"POSITION", pos}, {"JOINTS_0", j}, {"WEIGHTS_0", ws}}}}}}}};
  f.doc["nodes"] = {{{"mesh", 0}, {"skin", 0}}, {{"name", "j0"}}, {{"name", "j1"}}};
  f.doc["skins"] = {{{"joints", {1, 2}}}};
  const RiggedAsset a = load_json(dir, f.with_data_uri());
  const Primitive& pb = a.meshes[0].primitives[0];
  EXPECT_FLOAT_EQ(pb.weights[0], 1.0f);
  EXPECT_FLOAT_EQ(pb.weights[4], 100.0f / 255.0f);
  EXPECT_FLOAT_EQ(pb.weights[5], 100.0f / 255.0f);
  EXPECT_FLOAT_EQ(pb.weights[9], 0.2f);
  const Primitive& ps = a.meshes[0].primitives[1];
  EXPECT_FLOAT_EQ(ps.weights[0], 1.0f);
  EXPECT_FLOAT_EQ(ps.weights[4], 32768.0f / 65535.0f);
  // Non-indexed triangles: 0, 1, 2.
  ASSERT_EQ(pb.triangles.size(), 1u);
  EXPECT_EQ(pb.triangles[0], Vec3i(0, 1, 2));
  // No inverseBindMatrices = identity.
  EXPECT_TRUE(a.skins[0].inverse_bind[1].isIdentity(0.0));
}

TEST(GltfReader, TwoJointSetsConcatenate) {
  TempDir dir;
  GltfFixture f;
  const int pos = f.floats({0, 0, 0, 1, 0, 0, 0, 1, 0}, "VEC3");
  const int j0 =
      f.accessor(std::vector<std::uint8_t>{0, 1, 2, 3, 0, 1, 2, 3, 0, 1, 2, 3}, kUByte, "VEC4");
  const int j1 =
      f.accessor(std::vector<std::uint16_t>{4, 5, 0, 0, 4, 5, 0, 0, 4, 5, 0, 0}, kUShort, "VEC4");
  const int w0 = f.floats({.1f, .1f, .1f, .1f, .1f, .1f, .1f, .1f, .1f, .1f, .1f, .1f}, "VEC4");
  const int w1 = f.floats({.4f, .2f, 0, 0, .4f, .2f, 0, 0, .4f, .2f, 0, 0}, "VEC4");
  f.doc["meshes"] = {{{"primitives",
                       {{{"attributes",
                          {{"POSITION", pos},
                           {"JOINTS_0", j0},
                           {"WEIGHTS_0", w0},
                           {"JOINTS_1", j1},
                           {"WEIGHTS_1", w1}}}}}}}};
  f.doc["nodes"] = {{{"mesh", 0}, {"skin", 0}}, {}, {}, {}, {}, {}, {}};
  f.doc["skins"] = {{{"joints", {1, 2, 3, 4, 5, 6}}}};
  const RiggedAsset a = load_json(dir, f.with_data_uri());
  const Primitive& p = a.meshes[0].primitives[0];
  ASSERT_EQ(p.influences_per_vertex, 8);
  EXPECT_EQ(std::vector<int>(p.joints.begin() + 8, p.joints.begin() + 16),
            (std::vector<int>{0, 1, 2, 3, 4, 5, 0, 0}));
  EXPECT_FLOAT_EQ(p.weights[8 + 4], 0.4f);
  EXPECT_FLOAT_EQ(p.weights[8 + 5], 0.2f);
  // The rig uses all eight: vertex 1 moves with joint 4 (node 5) by 0.4 of its translation.
  RigState s = rest_state(a);
  s.locals[5].translation = Vec3(0, 0, 10);
  const auto v = skin_asset(a, prepare_skinning(a), topological_order(a), s, Pose{});
  EXPECT_NEAR(v[1].z(), 4.0, 1e-6);
}

TEST(GltfReader, SparseAccessors) {
  TempDir dir;
  GltfFixture f;
  const int base = f.floats({0, 0, 0, 1, 0, 0, 0, 1, 0, 1, 1, 0}, "VEC3");
  const int iv = f.add_view(std::vector<std::uint16_t>{1, 3});
  const int vv = f.add_view(std::vector<float>{5, 5, 5, 7, 7, 7});
  f.doc["accessors"][base]["sparse"] = {
      {"count", 2},
      {"indices", {{"bufferView", iv}, {"componentType", kUShort}}},
      {"values", {{"bufferView", vv}}}};
  // Sparse without a bufferView: zeros except element 2 (a typical morph target).
  const int iv2 = f.add_view(std::vector<std::uint8_t>{2, 0, 0, 0});
  const int vv2 = f.add_view(std::vector<float>{0, 0, 3});
  const int delta = f.add_accessor({{"componentType", kFloat},
                                    {"count", 4},
                                    {"type", "VEC3"},
                                    {"sparse",
                                     {{"count", 1},
                                      {"indices", {{"bufferView", iv2}, {"componentType", kUByte}}},
                                      {"values", {{"bufferView", vv2}}}}}});
  f.doc["meshes"] = {
      {{"primitives",
        {{{"attributes", {{"POSITION", base}}}, {"targets", {{{"POSITION", delta}}}}}}}}};
  f.doc["nodes"] = {{{"mesh", 0}}};
  const RiggedAsset a = load_json(dir, f.with_data_uri());
  const Primitive& p = a.meshes[0].primitives[0];
  EXPECT_EQ(p.positions[0], Vec3(0, 0, 0));
  EXPECT_EQ(p.positions[1], Vec3(5, 5, 5));
  EXPECT_EQ(p.positions[2], Vec3(0, 1, 0));
  EXPECT_EQ(p.positions[3], Vec3(7, 7, 7));
  ASSERT_EQ(p.targets.size(), 1u);
  EXPECT_EQ(p.targets[0].positions[2], Vec3(0, 0, 3));
  EXPECT_EQ(p.targets[0].positions[3], Vec3(0, 0, 0));
}

TEST(GltfReader, ByteStrideInterleaved) {
  TempDir dir;
  GltfFixture f;
  // position (3 floats) + uv (2 floats) interleaved, stride 20.
  const std::vector<float> inter = {0, 0, 0, 0.25f, 0.5f, 1, 0, 0, 0.75f, 1, 0, 1, 0, 0, 0};
  const int view = f.add_view(inter, 20);
  const int pos = f.add_accessor(
      {{"bufferView", view}, {"componentType", kFloat}, {"count", 3}, {"type", "VEC3"}});
  const int uv = f.add_accessor({{"bufferView", view},
                                 {"byteOffset", 12},
                                 {"componentType", kFloat},
                                 {"count", 3},
                                 {"type", "VEC2"}});
  f.doc["meshes"] = {{{"primitives", {{{"attributes", {{"POSITION", pos}, {"TEXCOORD_0", uv}}}}}}}};
  f.doc["nodes"] = {{{"mesh", 0}}};
  const RiggedAsset a = load_json(dir, f.with_data_uri());
  const Primitive& p = a.meshes[0].primitives[0];
  EXPECT_EQ(p.positions[1], Vec3(1, 0, 0));
  EXPECT_EQ(p.positions[2], Vec3(0, 1, 0));
  ASSERT_EQ(p.texcoords.size(), 1u);
  EXPECT_EQ(p.texcoords[0][1], Vec2(0.75, 1.0));
  EXPECT_EQ(p.texcoords[0][2], Vec2(0.0, 0.0));
}

TEST(GltfReader, StripFanAndPointsModes) {
  TempDir dir;
  GltfFixture f;
  const int pos = f.floats({0, 0, 0, 1, 0, 0, 0, 1, 0, 1, 1, 0, 2, 1, 0}, "VEC3");
  const int idx = f.accessor(std::vector<std::uint32_t>{0, 1, 2, 3, 4}, test::kUInt, "SCALAR");
  f.doc["meshes"] = {{{"primitives",
                       {{{"attributes", {{"POSITION", pos}}}, {"indices", idx}, {"mode", 5}},
                        {{"attributes", {{"POSITION", pos}}}, {"indices", idx}, {"mode", 6}},
                        {{"attributes", {{"POSITION", pos}}}, {"mode", 0}}}}}};
  f.doc["nodes"] = {{{"mesh", 0}}};
  const RiggedAsset a = load_json(dir, f.with_data_uri());
  const auto& strip = a.meshes[0].primitives[0].triangles;
  ASSERT_EQ(strip.size(), 3u);
  EXPECT_EQ(strip[0], Vec3i(0, 1, 2));
  EXPECT_EQ(strip[1], Vec3i(1, 3, 2));  // odd: swapped to keep the winding
  EXPECT_EQ(strip[2], Vec3i(2, 3, 4));
  const auto& fan = a.meshes[0].primitives[1].triangles;
  ASSERT_EQ(fan.size(), 3u);
  EXPECT_EQ(fan[0], Vec3i(1, 2, 0));
  EXPECT_EQ(fan[2], Vec3i(3, 4, 0));
  EXPECT_TRUE(a.meshes[0].primitives[2].triangles.empty());
  EXPECT_EQ(a.meshes[0].primitives[2].positions.size(), 5u);
  ASSERT_EQ(a.warnings.size(), 1u);
  EXPECT_NE(a.warnings[0].find("POINTS"), std::string::npos);
  // No scene: every parentless node is a root.
  EXPECT_EQ(a.roots, (std::vector<int>{0}));
}

TEST(GltfReader, MatrixNodes) {
  TempDir dir;
  GltfFixture f;
  const Mat4 trs = compose_trs(
      Vec3(1, 2, 3), Quat(Eigen::AngleAxisd(0.7, Vec3(1, 2, 0.5).normalized())), Vec3(2, 0.5, 1.5));
  Mat4 mirror =
      compose_trs(Vec3(0, 1, 0), Quat(Eigen::AngleAxisd(0.3, Vec3::UnitY())), Vec3(-1, 1, 1));
  Mat4 shear = Mat4::Identity();
  shear(0, 1) = 0.5;
  auto col_major = [](const Mat4& m) { return std::vector<double>(m.data(), m.data() + 16); };
  f.doc["nodes"] = {{{"matrix", col_major(trs)}, {"children", {1, 2}}},
                    {{"matrix", col_major(mirror)}},
                    {{"matrix", col_major(shear)}}};
  const RiggedAsset a = load_json(dir, f.doc);
  EXPECT_FALSE(a.nodes[0].has_matrix);
  EXPECT_TRUE(a.nodes[0].translation.isApprox(Vec3(1, 2, 3)));
  EXPECT_TRUE(a.nodes[0].scale.isApprox(Vec3(2, 0.5, 1.5)));
  EXPECT_TRUE(a.nodes[0].local_matrix().isApprox(trs, 1e-12));
  EXPECT_FALSE(a.nodes[1].has_matrix);
  EXPECT_LT(a.nodes[1].scale.prod(), 0.0);
  EXPECT_TRUE(a.nodes[1].local_matrix().isApprox(mirror, 1e-12));
  EXPECT_TRUE(a.nodes[2].has_matrix);
  EXPECT_TRUE(a.nodes[2].local_matrix().isApprox(shear, 0.0));
  // The rig composes them: world(2) = trs * shear.
  const auto world = forward_kinematics(a, topological_order(a), rest_state(a), {});
  EXPECT_TRUE(world[2].isApprox(trs * shear, 1e-12));
}

TEST(GltfReader, MorphTargetsWithDefaultAndNodeWeights) {
  TempDir dir;
  GltfFixture f;
  const int pos = f.floats({0, 0, 0, 1, 0, 0, 0, 1, 0}, "VEC3");
  const int d0 = f.floats({0, 0, 1, 0, 0, 1, 0, 0, 1}, "VEC3");
  const int d1 = f.floats({1, 0, 0, 0, 0, 0, 0, 0, 0}, "VEC3");
  const int n1 = f.floats({0, 1, 0, 0, 1, 0, 0, 1, 0}, "VEC3");
  f.doc["meshes"] = {{{"primitives",
                       {{{"attributes", {{"POSITION", pos}}},
                         {"targets", {{{"POSITION", d0}}, {{"POSITION", d1}, {"NORMAL", n1}}}}}}},
                      {"weights", {0.5, 0.25}}}};
  f.doc["nodes"] = {{{"mesh", 0}},
                    {{"mesh", 0}, {"weights", {1.0, 0.0}}, {"translation", {10, 0, 0}}}};
  const RiggedAsset a = load_json(dir, f.with_data_uri());
  ASSERT_EQ(a.meshes[0].default_weights, (std::vector<double>{0.5, 0.25}));
  ASSERT_EQ(a.meshes[0].primitives[0].targets.size(), 2u);
  EXPECT_EQ(a.meshes[0].primitives[0].targets[1].normals[0], Vec3(0, 1, 0));
  EXPECT_EQ(a.nodes[1].weights, (std::vector<double>{1.0, 0.0}));
  const SkinningData data = prepare_skinning(a);
  const auto v = skin_asset(a, data, topological_order(a), rest_state(a), Pose{});
  // Node 0: defaults 0.5 * d0 + 0.25 * d1.
  EXPECT_TRUE(v[0].isApprox(Vec3(0.25, 0, 0.5)));
  EXPECT_TRUE(v[2].isApprox(Vec3(0, 1, 0.5)));
  // Node 1: its own weights (1, 0), then it rides its node (+10 x).
  EXPECT_TRUE(v[3].isApprox(Vec3(10, 0, 1)));
}

TEST(GltfReader, AnimationSamplersStepLinearCubic) {
  TempDir dir;
  GltfFixture f;
  const int times = f.floats({0, 1, 3}, "SCALAR");
  const int step_out = f.floats({0, 0, 0, 10, 0, 0, 20, 0, 0}, "VEC3");
  const int lin_out = f.floats({0, 0, 0, 1, 0, 0, 1, 1, 1}, "VEC3");
  const int t2 = f.floats({0, 2}, "SCALAR");
  // CUBICSPLINE scale: (in, value, out) per key; value 1 -> 2 over two seconds,
  // out-tangent of key 0 = 1/s, in-tangent of key 1 = 0.
  const int cub_out = f.floats({9, 9, 9, 1, 1, 1, 1, 1, 1, 0, 0, 0, 2, 2, 2, 9, 9, 9}, "VEC3");
  const int w_times = f.floats({0, 1}, "SCALAR");
  const int w_out = f.floats({0, 1, 1, 0}, "SCALAR");  // two targets per key
  const int pos = f.floats({0, 0, 0, 1, 0, 0, 0, 1, 0}, "VEC3");
  const int d = f.floats({0, 0, 1, 0, 0, 1, 0, 0, 1}, "VEC3");
  f.doc["meshes"] = {{{"primitives",
                       {{{"attributes", {{"POSITION", pos}}},
                         {"targets", {{{"POSITION", d}}, {{"POSITION", d}}}}}}}}};
  f.doc["nodes"] = {
      {{"name", "a"}}, {{"name", "b"}}, {{"name", "c"}}, {{"name", "m"}, {"mesh", 0}}};
  f.doc["animations"] = {{{"name", "clip"},
                          {"samplers",
                           {{{"input", times}, {"output", step_out}, {"interpolation", "STEP"}},
                            {{"input", times}, {"output", lin_out}},
                            {{"input", t2}, {"output", cub_out}, {"interpolation", "CUBICSPLINE"}},
                            {{"input", w_times}, {"output", w_out}}}},
                          {"channels",
                           {{{"sampler", 0}, {"target", {{"node", 0}, {"path", "translation"}}}},
                            {{"sampler", 1}, {"target", {{"node", 1}, {"path", "translation"}}}},
                            {{"sampler", 2}, {"target", {{"node", 2}, {"path", "scale"}}}},
                            {{"sampler", 3}, {"target", {{"node", 3}, {"path", "weights"}}}}}}}};
  const RiggedAsset a = load_json(dir, f.with_data_uri());
  ASSERT_EQ(a.clips.size(), 1u);
  const Clip& c = a.clips[0];
  EXPECT_DOUBLE_EQ(c.duration, 3.0);
  EXPECT_EQ(c.samplers[0].interpolation, Interpolation::Step);
  EXPECT_EQ(c.samplers[2].interpolation, Interpolation::CubicSpline);
  EXPECT_EQ(c.samplers[3].components, 2);
  EXPECT_EQ(c.samplers[1].components, 3);
  const RigState s = sample_clip(a, "clip", 2.0);
  EXPECT_DOUBLE_EQ(s.locals[0].translation.x(), 10.0);               // STEP holds key 1
  EXPECT_TRUE(s.locals[1].translation.isApprox(Vec3(1, 0.5, 0.5)));  // halfway 1 -> 3
  // Hermite at u = 0.5, dt = 2: 0.5*1 + 0.125*2*1 + 0.5*2 - 0.125*2*0 = 1.75.
  const RigState s1 = sample_clip(a, "clip", 1.0);
  EXPECT_NEAR(s1.locals[2].scale.x(), 1.75, 1e-12);
  EXPECT_NEAR(s1.locals[2].scale.z(), 1.75, 1e-12);
  const RigState s2 = sample_clip(a, "clip", 0.25);
  ASSERT_EQ(s2.morph_weights[3].size(), 2u);
  EXPECT_NEAR(s2.morph_weights[3][0], 0.25, 1e-12);
  EXPECT_NEAR(s2.morph_weights[3][1], 0.75, 1e-12);
  // Morph weights of the clip reach the vertices: z = w0 + w1 = 1.
  const auto v = skin_asset(a, prepare_skinning(a), topological_order(a), s2, Pose{});
  EXPECT_NEAR(v[0].z(), 1.0, 1e-6);
}

TEST(GltfReader, MaterialAndTextureFromDataUri) {
  TempDir dir;
  GltfFixture f;
  const int pos = f.floats({0, 0, 0, 1, 0, 0, 0, 1, 0}, "VEC3");
  const int uv0 = f.floats({0, 0, 1, 0, 0, 1}, "VEC2");
  const int uv1 =
      f.accessor(std::vector<std::uint16_t>{0, 0, 65535, 0, 0, 65535}, kUShort, "VEC2", true);
  f.doc["images"] = {
      {{"uri", std::string("data:image/png;base64,") + test::kTinyPngBase64}, {"name", "tiny"}}};
  f.doc["textures"] = {{{"source", 0}}};
  f.doc["materials"] = {{{"name", "skin"},
                         {"doubleSided", true},
                         {"pbrMetallicRoughness",
                          {{"baseColorFactor", {0.5, 0.25, 1.0, 0.75}},
                           {"baseColorTexture", {{"index", 0}, {"texCoord", 1}}}}}}};
  f.doc["meshes"] = {
      {{"primitives",
        {{{"attributes", {{"POSITION", pos}, {"TEXCOORD_0", uv0}, {"TEXCOORD_1", uv1}}},
          {"material", 0}}}}}};
  f.doc["nodes"] = {{{"mesh", 0}}};
  const RiggedAsset a = load_json(dir, f.with_data_uri());
  ASSERT_EQ(a.materials.size(), 1u);
  const Material& m = a.materials[0];
  EXPECT_EQ(m.name, "skin");
  EXPECT_TRUE(m.double_sided);
  EXPECT_EQ(m.base_color_factor, Vec4(0.5, 0.25, 1.0, 0.75));
  EXPECT_EQ(m.base_color_texture, 0);
  EXPECT_EQ(m.base_color_texcoord, 1);
  EXPECT_EQ(a.meshes[0].primitives[0].texcoords[1][1], Vec2(1, 0));
  ASSERT_EQ(a.textures.size(), 1u);
  const Texture& t = a.textures[0];
  EXPECT_EQ(t.name, "tiny");
  EXPECT_EQ(t.mime_type, "image/png");
  ASSERT_EQ(t.width, 2);
  ASSERT_EQ(t.height, 2);
  // Row 0: red, green; row 1: blue, (10, 20, 30, 128).
  EXPECT_EQ(std::vector<int>(t.rgba->begin(), t.rgba->begin() + 4),
            (std::vector<int>{255, 0, 0, 255}));
  EXPECT_EQ(std::vector<int>(t.rgba->begin() + 4, t.rgba->begin() + 8),
            (std::vector<int>{0, 255, 0, 255}));
  EXPECT_EQ(std::vector<int>(t.rgba->begin() + 12, t.rgba->end()),
            (std::vector<int>{10, 20, 30, 128}));
  EXPECT_GT(t.encoded->size(), 8u);
  EXPECT_EQ((*t.encoded)[1], 'P');
  // The skinning tables pick TEXCOORD_1, the material's set.
  EXPECT_EQ(prepare_skinning(a).uvs[2], Vec2(0, 1));
}

TEST(GltfReader, TextureFromBufferViewAndExternalFile) {
  TempDir dir;
  GltfFixture f;
  std::vector<std::uint8_t> png;
  {
    // Decode the fixture PNG's base64 with the GLB path: put its bytes in a bufferView.
    const std::string b64 = test::kTinyPngBase64;
    static const std::string abc =
        "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
    std::uint32_t acc = 0;
    int bits = 0;
    for (char ch : b64) {
      if (ch == '=') break;
      acc = (acc << 6) | static_cast<std::uint32_t>(abc.find(ch));
      bits += 6;
      if (bits >= 8) png.push_back(static_cast<std::uint8_t>((acc >> (bits -= 8)) & 0xFF));
    }
  }
  const int view = f.add_view(png);
  dir.write("tex.png", png);
  f.doc["images"] = {{{"bufferView", view}, {"mimeType", "image/png"}}, {{"uri", "tex.png"}}};
  f.doc["textures"] = {{{"source", 0}, {"name", "from_view"}}, {{"source", 1}}};
  f.doc["nodes"] = nlohmann::json::array({nlohmann::json::object()});
  const RiggedAsset a = read_gltf(dir.write("t.glb", f.glb()));
  ASSERT_EQ(a.textures.size(), 2u);
  for (const Texture& t : a.textures) {
    ASSERT_EQ(t.width, 2);
    EXPECT_EQ((*t.rgba)[8 + 2], 255);  // blue pixel
    EXPECT_EQ(t.mime_type, "image/png");
    EXPECT_EQ(*t.encoded, png);
  }
  EXPECT_EQ(a.textures[0].name, "from_view");
  // Without decoding, the encoded bytes are still kept.
  const RiggedAsset raw = read_gltf(dir.path / "t.glb", GltfReadOptions{.decode_textures = false});
  EXPECT_EQ(raw.textures[0].width, 0);
  EXPECT_EQ(*raw.textures[0].encoded, png);
}

TEST(GltfReader, SeveralSkinsAndARigidMesh) {
  TempDir dir;
  GltfFixture f;
  const int pos = f.floats({0, 0, 0, 1, 0, 0, 0, 1, 0}, "VEC3");
  const int j =
      f.accessor(std::vector<std::uint8_t>{0, 0, 0, 0, 1, 0, 0, 0, 1, 0, 0, 0}, kUByte, "VEC4");
  const int w = f.floats({1, 0, 0, 0, 1, 0, 0, 0, 1, 0, 0, 0}, "VEC4");
  f.doc["meshes"] = {
      {{"primitives", {{{"attributes", {{"POSITION", pos}, {"JOINTS_0", j}, {"WEIGHTS_0", w}}}}}}},
      {{"primitives", {{{"attributes", {{"POSITION", pos}}}}}}}};
  // Node 0, 1 carry the skinned mesh with skins 0 and 1; node 2 the rigid mesh under joint 4.
  f.doc["nodes"] = {{{"mesh", 0}, {"skin", 0}, {"translation", {100, 0, 0}}},
                    {{"mesh", 0}, {"skin", 1}},
                    {{"mesh", 1}, {"translation", {0, 0, 1}}},
                    {{"translation", {1, 0, 0}}},
                    {{"translation", {0, 2, 0}}, {"children", {2}}}};
  f.doc["skins"] = {{{"joints", {3, 4}}}, {{"joints", {4, 3}}}};
  const RiggedAsset a = load_json(dir, f.with_data_uri());
  ASSERT_EQ(a.skins.size(), 2u);
  const SkinningData data = prepare_skinning(a);
  ASSERT_EQ(data.instances.size(), 3u);
  const auto v = skin_asset(a, data, topological_order(a), rest_state(a), Pose{});
  // Skin 0: vertex 0 follows node 3 (+1 x), the carrying node's +100 x is ignored.
  EXPECT_TRUE(v[0].isApprox(Vec3(1, 0, 0)));
  EXPECT_TRUE(v[1].isApprox(Vec3(1, 2, 0)));
  // Skin 1 swaps the joints.
  EXPECT_TRUE(v[3].isApprox(Vec3(0, 2, 0)));
  EXPECT_TRUE(v[4].isApprox(Vec3(2, 0, 0)));
  // Rigid mesh rides node 2 = node 4 (+2 y) then +1 z.
  EXPECT_TRUE(v[7].isApprox(Vec3(1, 2, 1)));
}

TEST(GltfReader, AcceptsKnownRequiredExtensionAndWarnsOnUsed) {
  TempDir dir;
  GltfFixture f = test::two_joint_strip();
  f.doc["extensionsRequired"] = {"KHR_mesh_quantization"};
  f.doc["extensionsUsed"] = {"KHR_mesh_quantization", "KHR_texture_transform"};
  const RiggedAsset a = load_json(dir, f.with_data_uri());
  ASSERT_EQ(a.warnings.size(), 1u);
  EXPECT_NE(a.warnings[0].find("KHR_texture_transform"), std::string::npos);
}

struct RigCounts {
  const char* file;
  std::size_t vertices, triangles, nodes;
  std::vector<std::size_t> skin_joints;
  std::size_t clips;
  std::size_t morph_meshes;
};

TEST(GltfReader, SharedRigsLoadWithExpectedCounts) {
  A3SYN_REQUIRE_SHARED();
  // Counts read independently from each file's JSON chunk.
  const std::vector<RigCounts> rigs = {
      {"Alpaca.glb", 4185, 2060, 48, {46}, 13, 0},
      {"Cow.glb", 4984, 2450, 44, {42}, 13, 0},
      {"Deer.glb", 4312, 2098, 48, {46}, 13, 0},
      {"Donkey.glb", 4082, 2000, 52, {50}, 13, 0},
      {"Dragon.glb", 2740, 4562, 15, {13}, 8, 0},
      {"Fox.glb", 3778, 1848, 53, {51}, 12, 0},
      {"Horse.glb", 4462, 2182, 52, {50}, 13, 0},
      {"Husky.glb", 3937, 1920, 51, {49}, 12, 0},
      {"KhronosFox.glb", 1728, 576, 26, {24}, 3, 0},
      {"RobotExpressive.glb", 7214, 3237, 84, {43, 43, 43, 43}, 14, 3},
      {"ShibaInu.glb", 3986, 1950, 48, {46}, 12, 0},
      {"Stag.glb", 7468, 3670, 41, {38}, 13, 0},
      {"Wolf.glb", 4026, 1962, 53, {51}, 12, 0},
  };
  for (const RigCounts& r : rigs) {
    SCOPED_TRACE(r.file);
    const RiggedAsset a = load_asset(test::shared_dir() / "assets" / "rigs" / r.file);
    std::size_t nv = 0, nt = 0, morph = 0;
    for (const Mesh& m : a.meshes) {
      bool has_targets = false;
      for (const Primitive& p : m.primitives) {
        nv += p.positions.size();
        nt += p.triangles.size();
        has_targets = has_targets || !p.targets.empty();
        EXPECT_EQ(p.influences_per_vertex == 0 ? 0u : p.joints.size(),
                  p.positions.size() * p.influences_per_vertex);
      }
      morph += has_targets;
    }
    EXPECT_EQ(nv, r.vertices);
    EXPECT_EQ(nt, r.triangles);
    EXPECT_EQ(a.nodes.size(), r.nodes);
    std::vector<std::size_t> sj;
    for (const Skin& s : a.skins) sj.push_back(s.joints.size());
    EXPECT_EQ(sj, r.skin_joints);
    EXPECT_EQ(a.clips.size(), r.clips);
    EXPECT_EQ(morph, r.morph_meshes);
    for (const Clip& c : a.clips) EXPECT_GT(c.duration, 0.0) << c.name;
    EXPECT_TRUE(a.warnings.empty()) << a.warnings.front();
    // Skinned at rest, every vertex is finite.
    const auto v = skin_asset(a, prepare_skinning(a), topological_order(a), rest_state(a), Pose{});
    EXPECT_EQ(v.size(), r.vertices);
    for (const Vec3& p : v) ASSERT_TRUE(p.allFinite());
  }
  const RiggedAsset fox = read_gltf(test::shared_dir() / "assets" / "rigs" / "KhronosFox.glb");
  ASSERT_EQ(fox.textures.size(), 1u);
  EXPECT_EQ(fox.textures[0].mime_type, "image/png");
  EXPECT_GT(fox.textures[0].width, 0);
  EXPECT_EQ(fox.textures[0].rgba->size(),
            static_cast<std::size_t>(fox.textures[0].width * fox.textures[0].height * 4));
  EXPECT_GE(fox.materials.at(0).base_color_texture, 0);
}

}  // namespace
}  // namespace a3syn
