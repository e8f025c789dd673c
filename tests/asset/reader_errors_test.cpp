// Bad input: each case throws the documented type with one line naming the file and the problem.
#include <gtest/gtest.h>

#include <cstdio>
#include <cstdlib>
#include <functional>
#include <random>
#include <typeinfo>

#include "a3syn/asset/gltf_reader.h"
#include "a3syn/asset/load.h"
#include "a3syn/core/errors.h"
#include "a3syn/rig/clip_sampling.h"
#include "a3syn/rig/forward_kinematics.h"
#include "a3syn/rig/lbs.h"
#include "gltf_fixture.h"

namespace a3syn {
namespace {

using test::GltfFixture;
using test::TempDir;

//! Runs f, expects exception E whose single-line message contains every piece.
template <typename E>
void expect_error(const std::function<void()>& f, const std::vector<std::string>& pieces) {
  try {
    f();
    ADD_FAILURE() << "no exception";
  } catch (const E& e) {
    const std::string what = e.what();
    if (std::getenv("A3SYN_PRINT_ERRORS")) std::printf("%s\n", what.c_str());
    EXPECT_EQ(what.find('\n'), std::string::npos) << "message is not one line: " << what;
    for (const std::string& p : pieces)
      EXPECT_NE(what.find(p), std::string::npos) << "'" << p << "' not in: " << what;
  } catch (const std::exception& e) {
    ADD_FAILURE() << "wrong exception type: " << e.what();
  }
}

TEST(ReaderErrors, TruncatedGlb) {
  TempDir dir;
  const std::vector<std::uint8_t> glb = test::two_joint_strip().glb();
  for (std::size_t cut : {std::size_t{7}, std::size_t{16}, std::size_t{40}, glb.size() - 5}) {
    const auto path = dir.write("cut" + std::to_string(cut) + ".glb",
                                std::vector<std::uint8_t>(glb.begin(), glb.begin() + cut));
    expect_error<InvalidInput>([&] { read_gltf(path); }, {path.string(), "truncated GLB"});
  }
  // A BIN chunk shorter than the buffer it holds (header lengths made consistent).
  GltfFixture f = test::two_joint_strip();
  nlohmann::json d = f.doc;
  d["buffers"] = {{{"byteLength", f.bin.size() + 64}}};
  // Rebuild by hand: JSON chunk with the larger byteLength.
  std::string text = d.dump();
  while (text.size() % 4) text += ' ';
  std::vector<std::uint8_t> out;
  auto u32 = [&](std::uint32_t x) {
    for (int i = 0; i < 4; ++i) out.push_back(static_cast<std::uint8_t>(x >> (8 * i)));
  };
  u32(0x46546C67), u32(2), u32(static_cast<std::uint32_t>(12 + 8 + text.size() + 8 + f.bin.size()));
  u32(static_cast<std::uint32_t>(text.size())), u32(0x4E4F534A);
  out.insert(out.end(), text.begin(), text.end());
  u32(static_cast<std::uint32_t>(f.bin.size())), u32(0x004E4942);
  out.insert(out.end(), f.bin.begin(), f.bin.end());
  const auto path = dir.write("short_bin.glb", out);
  expect_error<InvalidInput>([&] { read_gltf(path); }, {path.string(), "BIN chunk has"});
}

TEST(ReaderErrors, BrokenJson) {
  TempDir dir;
  const auto path =
      dir.write("broken.gltf", std::string("{\"asset\": {\"version\": \"2.0\"}, \"nodes\": [ {"));
  expect_error<InvalidInput>([&] { read_gltf(path); }, {path.string(), "invalid JSON"});
  expect_error<InvalidInput>([&] { load_asset(path); }, {path.string(), "invalid JSON"});
  // Broken JSON inside a GLB.
  std::vector<std::uint8_t> glb = test::two_joint_strip().glb();
  glb[20] = '[';
  glb[21] = '}';
  const auto gpath = dir.write("broken.glb", glb);
  expect_error<InvalidInput>([&] { read_gltf(gpath); }, {gpath.string(), "not valid JSON"});
}

TEST(ReaderErrors, MissingBufferFile) {
  TempDir dir;
  GltfFixture f = test::two_joint_strip();
  nlohmann::json d = f.doc;
  d["buffers"] = {{{"byteLength", f.bin.size()}, {"uri", "gone.bin"}}};
  const auto path = dir.write("m.gltf", d.dump());
  expect_error<IoError>([&] { read_gltf(path); },
                        {path.string(), "buffer 0", "gone.bin", "not found"});
  expect_error<IoError>([&] { load_asset(path); }, {path.string(), "gone.bin"});
}

TEST(ReaderErrors, AccessorOutOfRange) {
  TempDir dir;
  {
    GltfFixture f = test::two_joint_strip();
    f.doc["accessors"][0]["count"] = 400;  // POSITION reads past its bufferView
    const auto path = dir.write("a.gltf", f.with_data_uri().dump());
    expect_error<InvalidInput>([&] { read_gltf(path); }, {path.string(), "accessor 0", "POSITION",
                                                          "bufferView has 48 bytes"});
  }
  {
    GltfFixture f = test::two_joint_strip();
    f.doc["bufferViews"][0]["byteLength"] = 100000;  // bufferView past its buffer
    const auto path = dir.write("b.gltf", f.with_data_uri().dump());
    expect_error<InvalidInput>([&] { read_gltf(path); },
                               {path.string(), "accessor 0", "outside buffer 0"});
  }
  {
    GltfFixture f = test::two_joint_strip();
    f.doc["meshes"][0]["primitives"][0]["attributes"]["POSITION"] = 42;  // no such accessor
    const auto path = dir.write("c.gltf", f.with_data_uri().dump());
    expect_error<InvalidInput>([&] { read_gltf(path); },
                               {path.string(), "attributes.POSITION = 42", "accessors"});
  }
  {
    GltfFixture f = test::two_joint_strip();
    const std::vector<std::uint16_t> bad = {0, 1, 9};
    f.doc["meshes"][0]["primitives"][0]["indices"] = f.accessor(bad, test::kUShort, "SCALAR");
    const auto path = dir.write("d.gltf", f.with_data_uri().dump());
    expect_error<InvalidInput>([&] { read_gltf(path); },
                               {path.string(), "indices", "index 9", "out of range"});
  }
  {
    GltfFixture f = test::two_joint_strip();
    const int iv = f.add_view(std::vector<std::uint16_t>{7, 0});
    const int vv = f.add_view(std::vector<float>{1, 1, 1});
    f.doc["accessors"][0]["sparse"] = {
        {"count", 1},
        {"indices", {{"bufferView", iv}, {"componentType", test::kUShort}}},
        {"values", {{"bufferView", vv}}}};
    const auto path = dir.write("e.gltf", f.with_data_uri().dump());
    expect_error<InvalidInput>([&] { read_gltf(path); },
                               {path.string(), "accessor 0", "sparse index 7"});
  }
}

TEST(ReaderErrors, WeightsNameMissingJoint) {
  TempDir dir;
  GltfFixture f = test::two_joint_strip();
  const int joints =
      f.accessor(std::vector<std::uint8_t>{0, 0, 0, 0, 5, 0, 0, 0, 1, 0, 0, 0, 1, 0, 0, 0},
                 test::kUByte, "VEC4");
  f.doc["meshes"][0]["primitives"][0]["attributes"]["JOINTS_0"] = joints;
  const auto path = dir.write("w.glb", f.glb());
  expect_error<InvalidInput>(
      [&] { read_gltf(path); },
      {path.string(), "vertex 1", "weights name joint 5 but skin 0 has 2 joints"});
}

TEST(ReaderErrors, NotAModel) {
  TempDir dir;
  const auto txt = dir.write("notes.txt", std::string("hello, not a model\n"));
  expect_error<InvalidInput>([&] { load_asset(txt); }, {txt.string(), "not a model"});
  const auto png = dir.write(
      "picture.glb", std::vector<std::uint8_t>{0x89, 'P', 'N', 'G', '\r', '\n', 0x1a, '\n', 0, 0});
  expect_error<InvalidInput>([&] { load_asset(png); }, {png.string(), "not a model"});
  const auto empty = dir.write("empty.gltf", std::string());
  expect_error<InvalidInput>([&] { read_gltf(empty); }, {empty.string(), "not a model", "empty"});
  expect_error<IoError>([&] { load_asset(dir.path / "nowhere.glb"); },
                        {"nowhere.glb", "not found"});
  expect_error<InvalidInput>([&] { load_asset(dir.path); }, {dir.path.string(), "is a directory"});
}

TEST(ReaderErrors, UnknownClipName) {
  TempDir dir;
  GltfFixture f = test::two_joint_strip();
  const int t = f.floats({0, 1}, "SCALAR");
  const int v = f.floats({0, 0, 0, 1, 0, 0}, "VEC3");
  f.doc["animations"] = {
      {{"name", "Walk"},
       {"samplers", {{{"input", t}, {"output", v}}}},
       {"channels", {{{"sampler", 0}, {"target", {{"node", 1}, {"path", "translation"}}}}}}}};
  const auto path = dir.write("clips.glb", f.glb());
  const RiggedAsset a = read_gltf(path);
  expect_error<InvalidInput>([&] { sample_clip(a, "Fly", 0.5); },
                             {path.string(), "no clip named 'Fly'", "Walk"});
}

TEST(ReaderErrors, UnknownRequiredExtensionAndOtherMalformations) {
  TempDir dir;
  auto expect_invalid = [&](const std::string& name, const std::function<void(GltfFixture&)>& edit,
                            const std::vector<std::string>& pieces) {
    GltfFixture f = test::two_joint_strip();
    edit(f);
    const auto path = dir.write(name, f.with_data_uri().dump());
    std::vector<std::string> all = pieces;
    all.push_back(path.string());
    expect_error<InvalidInput>([&] { read_gltf(path); }, all);
  };
  expect_invalid(
      "ext.gltf",
      [](GltfFixture& f) { f.doc["extensionsRequired"] = {"KHR_draco_mesh_compression"}; },
      {"requires extension", "KHR_draco_mesh_compression"});
  expect_invalid("ver.gltf", [](GltfFixture& f) { f.doc["asset"]["version"] = "1.0"; },
                 {"version '1.0'"});
  expect_invalid("cycle.gltf", [](GltfFixture& f) { f.doc["nodes"][2]["children"] = {1}; },
                 {"cycle"});
  expect_invalid("twoparents.gltf", [](GltfFixture& f) { f.doc["nodes"][0]["children"] = {2}; },
                 {"child of both"});
  expect_invalid("type.gltf", [](GltfFixture& f) { f.doc["accessors"][0]["type"] = "VEC7"; },
                 {"accessor 0", "VEC7"});
  expect_invalid("ctype.gltf",
                 [](GltfFixture& f) { f.doc["accessors"][0]["componentType"] = 1234; },
                 {"accessor 0", "1234"});
  expect_invalid("ibm.gltf", [](GltfFixture& f) { f.doc["accessors"][4]["count"] = 1; },
                 {"inverseBindMatrices", "1 matrices for 2 joints"});
  expect_invalid("count.gltf", [](GltfFixture& f) { f.doc["accessors"][1]["count"] = "six"; },
                 {"count is not an integer"});
  expect_invalid("mismatch.gltf", [](GltfFixture& f) { f.doc["accessors"][3]["count"] = 3; },
                 {"WEIGHTS_0", "3 elements but POSITION has 4"});
  expect_invalid("b64.gltf", [](GltfFixture& f) { f.doc["nodes"][0]["mesh"] = 3; },
                 {"node 0.mesh = 3"});
  {
    GltfFixture f = test::two_joint_strip();
    nlohmann::json d = f.with_data_uri();
    d["buffers"][0]["uri"] = "data:application/octet-stream;base64,@@@@";
    const auto path = dir.write("badb64.gltf", d.dump());
    expect_error<InvalidInput>([&] { read_gltf(path); },
                               {path.string(), "buffer 0", "not valid base64"});
  }
  {
    GltfFixture f = test::two_joint_strip();
    nlohmann::json d = f.with_data_uri();
    d["buffers"][0]["byteLength"] = f.bin.size() * 2;
    const auto path = dir.write("short.gltf", d.dump());
    expect_error<InvalidInput>([&] { read_gltf(path); },
                               {path.string(), "buffer 0", "byteLength says"});
  }
}

}  // namespace
}  // namespace a3syn

namespace a3syn {
namespace {

//! A GLB with most features: skin, two influence sets, sparse morph, clip, texture.
std::vector<std::uint8_t> kitchen_sink_glb() {
  GltfFixture f = test::two_joint_strip();
  const int t = f.floats({0, 1, 2}, "SCALAR");
  const int v = f.floats({0, 0, 0, 1, 0, 0, 1, 0, 0, 1, 0, 0}, "VEC4");
  const int iv = f.add_view(std::vector<std::uint16_t>{1, 0});
  const int vv = f.add_view(std::vector<float>{0, 0, 1});
  const int delta =
      f.add_accessor({{"componentType", test::kFloat},
                      {"count", 4},
                      {"type", "VEC3"},
                      {"sparse",
                       {{"count", 1},
                        {"indices", {{"bufferView", iv}, {"componentType", test::kUShort}}},
                        {"values", {{"bufferView", vv}}}}}});
  f.doc["meshes"][0]["primitives"][0]["targets"] = {{{"POSITION", delta}}};
  f.doc["meshes"][0]["weights"] = {0.5};
  f.doc["animations"] = {
      {{"name", "Spin"},
       {"samplers", {{{"input", t}, {"output", v}, {"interpolation", "LINEAR"}}}},
       {"channels", {{{"sampler", 0}, {"target", {{"node", 2}, {"path", "rotation"}}}}}}}};
  f.doc["images"] = {{{"uri", std::string("data:image/png;base64,") + test::kTinyPngBase64}}};
  f.doc["textures"] = {{{"source", 0}}};
  f.doc["materials"] = {{{"pbrMetallicRoughness", {{"baseColorTexture", {{"index", 0}}}}}}};
  f.doc["meshes"][0]["primitives"][0]["material"] = 0;
  return f.glb();
}

// Whatever the bytes, the reader either loads or throws one of its two types, and never
// reads out of bounds (run under AddressSanitizer to see the latter).
TEST(ReaderErrors, DamagedFilesOnlyThrowInvalidInputOrIoError) {
  const std::vector<std::uint8_t> good = kitchen_sink_glb();
  const RiggedAsset ok = read_gltf_bytes(good, ".", "sink.glb");
  ASSERT_EQ(ok.clips.size(), 1u);
  ASSERT_EQ(ok.textures.at(0).width, 2);
  int loaded = 0, rejected = 0;
  auto attempt = [&](const std::vector<std::uint8_t>& bytes, const std::string& what) {
    try {
      const RiggedAsset a =
          read_gltf_bytes(bytes, std::filesystem::temp_directory_path(), "damaged.glb");
      const SkinningData d = prepare_skinning(a);
      (void)skin_asset(a, d, topological_order(a), rest_state(a), Pose{});
      ++loaded;
    } catch (const InvalidInput&) {
      ++rejected;
    } catch (const IoError&) {
      ++rejected;
    } catch (const std::exception& e) {
      ADD_FAILURE() << what << ": unexpected " << typeid(e).name() << ": " << e.what();
    }
  };
  for (std::size_t n = 0; n < good.size(); ++n)
    attempt(std::vector<std::uint8_t>(good.begin(), good.begin() + static_cast<std::ptrdiff_t>(n)),
            "cut at " + std::to_string(n));
  std::mt19937 rng(1234);
  for (int trial = 0; trial < 3000; ++trial) {
    std::vector<std::uint8_t> bad = good;
    const int flips = 1 + trial % 3;
    for (int k = 0; k < flips; ++k) {
      const std::size_t at = std::uniform_int_distribution<std::size_t>(0, bad.size() - 1)(rng);
      // Digits keep JSON valid more often, so numbers (counts, offsets, indices) get damaged.
      bad[at] = trial % 2 ? static_cast<std::uint8_t>('0' + rng() % 10)
                          : static_cast<std::uint8_t>(rng());
    }
    attempt(bad, "trial " + std::to_string(trial));
  }
  EXPECT_GT(rejected, 0);
  EXPECT_GT(loaded, 0);
}

}  // namespace
}  // namespace a3syn
