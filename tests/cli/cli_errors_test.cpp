// Bad input through the command line: one line naming the file and the problem, exit code 2,
// and no output file. The files are written here by hand, byte by byte.
#include <gtest/gtest.h>

#include <cstring>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <vector>

#include "support/run_cli.h"

namespace fs = std::filesystem;
using a3syn::test::run_cli;

namespace {

std::string base64(const std::vector<unsigned char>& in) {
  static const char* t = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  std::string out;
  std::size_t i = 0;
  for (; i + 2 < in.size(); i += 3) {
    const unsigned v = (in[i] << 16) | (in[i + 1] << 8) | in[i + 2];
    out += {t[v >> 18], t[(v >> 12) & 63], t[(v >> 6) & 63], t[v & 63]};
  }
  if (i + 1 == in.size()) {
    const unsigned v = in[i] << 16;
    out += {t[v >> 18], t[(v >> 12) & 63], '=', '='};
  } else if (i + 2 == in.size()) {
    const unsigned v = (in[i] << 16) | (in[i + 1] << 8);
    out += {t[v >> 18], t[(v >> 12) & 63], t[(v >> 6) & 63], '='};
  }
  return out;
}

template <class T>
void put(std::vector<unsigned char>& b, T v) {
  unsigned char raw[sizeof(T)];
  std::memcpy(raw, &v, sizeof(T));
  b.insert(b.end(), raw, raw + sizeof(T));
}

// One skinned triangle with a one-joint skin: positions, joints, weights, indices, IBM.
std::vector<unsigned char> triangle_buffer(unsigned char joint_index) {
  std::vector<unsigned char> b;
  const float p[9] = {0, 0, 0, 1, 0, 0, 0, 1, 0};
  for (float f : p) put(b, f);                                            // 0..36
  for (int v = 0; v < 3; ++v) b.insert(b.end(), {joint_index, 0, 0, 0});  // 36..48
  for (int v = 0; v < 3; ++v)
    for (float w : {1.f, 0.f, 0.f, 0.f}) put(b, w);             // 48..96
  for (unsigned short i : {0, 1, 2}) put(b, i);                 // 96..102
  put(b, static_cast<unsigned short>(0));                       // pad to 104
  for (int k = 0; k < 16; ++k) put(b, k % 5 == 0 ? 1.f : 0.f);  // 104..168 identity
  return b;
}

nlohmann::json triangle_gltf(const std::string& buffer_uri, int position_count) {
  using nlohmann::json;
  return json{
      {"asset", {{"version", "2.0"}}},
      {"scene", 0},
      {"scenes", json::array({{{"nodes", {0, 1}}}})},
      {"nodes", json::array({{{"name", "mesh"}, {"mesh", 0}, {"skin", 0}}, {{"name", "bone"}}})},
      {"skins", json::array({{{"joints", {1}}, {"inverseBindMatrices", 4}}})},
      {"meshes",
       json::array(
           {{{"primitives",
              json::array({{{"attributes", {{"POSITION", 0}, {"JOINTS_0", 1}, {"WEIGHTS_0", 2}}},
                            {"indices", 3}}})}}})},
      {"buffers", json::array({{{"byteLength", 168}, {"uri", buffer_uri}}})},
      {"bufferViews", json::array({{{"buffer", 0}, {"byteOffset", 0}, {"byteLength", 36}},
                                   {{"buffer", 0}, {"byteOffset", 36}, {"byteLength", 12}},
                                   {{"buffer", 0}, {"byteOffset", 48}, {"byteLength", 48}},
                                   {{"buffer", 0}, {"byteOffset", 96}, {"byteLength", 6}},
                                   {{"buffer", 0}, {"byteOffset", 104}, {"byteLength", 64}}})},
      {"accessors",
       json::array(
           {{{"bufferView", 0},
             {"componentType", 5126},
             {"count", position_count},
             {"type", "VEC3"},
             {"min", {0, 0, 0}},
             {"max", {1, 1, 0}}},
            {{"bufferView", 1}, {"componentType", 5121}, {"count", 3}, {"type", "VEC4"}},
            {{"bufferView", 2}, {"componentType", 5126}, {"count", 3}, {"type", "VEC4"}},
            {{"bufferView", 3}, {"componentType", 5123}, {"count", 3}, {"type", "SCALAR"}},
            {{"bufferView", 4}, {"componentType", 5126}, {"count", 1}, {"type", "MAT4"}}})}};
}

class CliErrors : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() / ("a3syn_cli_errors_" + std::to_string(::getpid()));
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }

  fs::path write(const std::string& name, const std::string& bytes) {
    std::ofstream(dir_ / name, std::ios::binary) << bytes;
    return dir_ / name;
  }
  fs::path write_gltf(const std::string& name, const nlohmann::json& j) {
    return write(name, j.dump());
  }

  std::string data_uri(unsigned char joint = 0) {
    return "data:application/octet-stream;base64," + base64(triangle_buffer(joint));
  }

  // Runs `a3syn skin FILE -o OUT` (and convert) and checks the contract for bad input.
  void expect_bad_input(const fs::path& file, const std::string& must_mention,
                        const std::string& extra = "") {
    for (const std::string cmd : {"skin", "convert"}) {
      const fs::path out = dir_ / (cmd == "skin" ? "out.json" : "out.glb");
      const auto r =
          run_cli(cmd + " '" + file.string() + "' " + extra + " -o '" + out.string() + "'");
      SCOPED_TRACE(cmd + " stderr: " + r.err);
      EXPECT_EQ(r.exit_code, 2);
      EXPECT_EQ(a3syn::test::line_count(r.err), 1);
      EXPECT_NE(r.err.find(file.filename().string()), std::string::npos)
          << "message must name the file";
      EXPECT_NE(r.err.find(must_mention), std::string::npos)
          << "message must say: " << must_mention;
      EXPECT_FALSE(fs::exists(out)) << "no output file on error";
      if (!extra.empty()) break;  // --clip only applies to skin
    }
  }

  fs::path dir_;
};

}  // namespace

TEST_F(CliErrors, ValidTriangleSkins) {
  // The control case: the hand-made file itself is fine, so the failures below are the defects.
  const fs::path f = write_gltf("ok.gltf", triangle_gltf(data_uri(), 3));
  const fs::path out = dir_ / "ok.json";
  const auto r = run_cli("skin '" + f.string() + "' -o '" + out.string() + "'");
  EXPECT_EQ(r.exit_code, 0) << r.err;
  ASSERT_TRUE(fs::exists(out));
  const auto j = nlohmann::json::parse(a3syn::test::slurp(out));
  ASSERT_EQ(j["meshes"].size(), 1u);
  EXPECT_EQ(j["meshes"][0]["vertices"].size(), 3u);
}

TEST_F(CliErrors, TruncatedGlb) {
  const std::vector<unsigned char> bin = triangle_buffer(0);
  nlohmann::json j = triangle_gltf("", 3);
  j["buffers"][0].erase("uri");
  std::string json = j.dump();
  while (json.size() % 4) json += ' ';
  std::string glb;
  auto u32 = [&](std::uint32_t v) { glb.append(reinterpret_cast<const char*>(&v), 4); };
  u32(0x46546C67);
  u32(2);
  u32(static_cast<std::uint32_t>(12 + 8 + json.size() + 8 + bin.size()));
  u32(static_cast<std::uint32_t>(json.size()));
  u32(0x4E4F534A);
  glb += json;
  u32(static_cast<std::uint32_t>(bin.size()));
  u32(0x004E4942);
  glb.append(reinterpret_cast<const char*>(bin.data()), bin.size());
  // The whole file is fine; cut it in the middle of the binary chunk.
  const fs::path whole = write("whole.glb", glb);
  EXPECT_EQ(
      run_cli("skin '" + whole.string() + "' -o '" + (dir_ / "w.json").string() + "'").exit_code,
      0);
  const fs::path f = write("truncated.glb", glb.substr(0, glb.size() - 60));
  expect_bad_input(f, "truncated");
}

TEST_F(CliErrors, BrokenJson) {
  const std::string text = triangle_gltf(data_uri(), 3).dump();
  expect_bad_input(write("broken.gltf", text.substr(0, text.size() / 2)), "JSON");
}

TEST_F(CliErrors, MissingBufferFile) {
  expect_bad_input(write_gltf("nobuffer.gltf", triangle_gltf("missing.bin", 3)), "missing.bin");
}

TEST_F(CliErrors, AccessorOutOfRange) {
  expect_bad_input(write_gltf("accessor.gltf", triangle_gltf(data_uri(), 1000)), "accessor");
}

TEST_F(CliErrors, WeightsNameMissingJoint) {
  expect_bad_input(write_gltf("joint.gltf", triangle_gltf(data_uri(5), 3)), "joint");
}

TEST_F(CliErrors, NotAModel) {
  expect_bad_input(write("notes.glb", "These are my notes, not a model.\n"), "not a model");
  expect_bad_input(write("notes.txt", "These are my notes, not a model.\n"), "not a model");
}

TEST_F(CliErrors, UnknownClipName) {
  const fs::path f = write_gltf("clipless.gltf", triangle_gltf(data_uri(), 3));
  expect_bad_input(f, "Nope", "--clip Nope --time 0.5");
}

TEST_F(CliErrors, MissingArgumentsIsExitTwo) {
  const auto r = run_cli("skin");
  EXPECT_EQ(r.exit_code, 2);
}
