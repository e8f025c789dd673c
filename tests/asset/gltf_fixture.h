#pragma once
// Builds small glTF documents in tests: binary data goes into one buffer, and the result is
// written as a .glb, a .gltf with a data URI, or a .gltf with an external .bin.
#include <gtest/gtest.h>

#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <random>
#include <string>
#include <vector>

namespace a3syn::test {

inline std::string base64_encode(const std::vector<std::uint8_t>& in) {
  static const char* a = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  std::string out;
  for (std::size_t i = 0; i < in.size(); i += 3) {
    const std::uint32_t n = (std::uint32_t{in[i]} << 16) | (i + 1 < in.size() ? std::uint32_t{in[i + 1]} << 8 : 0u) |
                            (i + 2 < in.size() ? std::uint32_t{in[i + 2]} : 0u);
    out += a[(n >> 18) & 63];
    out += a[(n >> 12) & 63];
    out += i + 1 < in.size() ? a[(n >> 6) & 63] : '=';
    out += i + 2 < in.size() ? a[n & 63] : '=';
  }
  return out;
}

//! A 2x2 RGBA PNG: red, green / blue, (10,20,30,128) (encoded once with zlib, kept as text).
inline const char* kTinyPngBase64 =
    "iVBORw0KGgoAAAANSUhEUgAAAAIAAAACCAYAAABytg0kAAAAFUlEQVR4nGP4z8DwHwyB9H8uEbkGAEDyBrcbhBVDAAAAAElFTkSuQmCC";

constexpr int kByte = 5120, kUByte = 5121, kShort = 5122, kUShort = 5123, kUInt = 5125, kFloat = 5126;

struct GltfFixture {
  nlohmann::json doc = {{"asset", {{"version", "2.0"}}}};
  std::vector<std::uint8_t> bin;

  //! Appends raw bytes (4-byte aligned) as a bufferView; returns its index.
  int add_view(const void* data, std::size_t size, int stride = 0) {
    while (bin.size() % 4) bin.push_back(0);
    const std::size_t offset = bin.size();
    bin.resize(offset + size);
    std::memcpy(bin.data() + offset, data, size);
    nlohmann::json v = {{"buffer", 0}, {"byteOffset", offset}, {"byteLength", size}};
    if (stride) v["byteStride"] = stride;
    doc["bufferViews"].push_back(v);
    return static_cast<int>(doc["bufferViews"].size()) - 1;
  }
  template <typename T>
  int add_view(const std::vector<T>& data, int stride = 0) {
    return add_view(data.data(), data.size() * sizeof(T), stride);
  }
  int add_accessor(nlohmann::json a) {
    doc["accessors"].push_back(std::move(a));
    return static_cast<int>(doc["accessors"].size()) - 1;
  }
  //! View + accessor over tightly packed data of componentType ctype.
  template <typename T>
  int accessor(const std::vector<T>& data, int ctype, const std::string& type, bool normalized = false) {
    const int width = type == "SCALAR" ? 1 : type == "VEC2" ? 2 : type == "VEC3" ? 3 : type == "VEC4" ? 4 : 16;
    nlohmann::json a = {{"bufferView", add_view(data)},
                        {"componentType", ctype},
                        {"count", data.size() / width},
                        {"type", type}};
    if (normalized) a["normalized"] = true;
    return add_accessor(a);
  }
  int floats(const std::vector<float>& v, const std::string& type) { return accessor(v, kFloat, type); }

  nlohmann::json with_data_uri() const {
    nlohmann::json d = doc;
    d["buffers"] = {{{"byteLength", bin.size()}, {"uri", "data:application/octet-stream;base64," + base64_encode(bin)}}};
    return d;
  }
  std::vector<std::uint8_t> glb() const {
    nlohmann::json d = doc;
    d["buffers"] = {{{"byteLength", bin.size()}}};
    std::string js = d.dump();
    while (js.size() % 4) js += ' ';
    std::vector<std::uint8_t> b = bin;
    while (b.size() % 4) b.push_back(0);
    std::vector<std::uint8_t> out;
    auto u32 = [&](std::uint32_t x) {
      for (int i = 0; i < 4; ++i) out.push_back(static_cast<std::uint8_t>(x >> (8 * i)));
    };
    u32(0x46546C67);
    u32(2);
    u32(static_cast<std::uint32_t>(12 + 8 + js.size() + 8 + b.size()));
    u32(static_cast<std::uint32_t>(js.size()));
    u32(0x4E4F534A);
    out.insert(out.end(), js.begin(), js.end());
    u32(static_cast<std::uint32_t>(b.size()));
    u32(0x004E4942);
    out.insert(out.end(), b.begin(), b.end());
    return out;
  }
};

//! A fresh directory under the system temp dir, removed with the object.
struct TempDir {
  std::filesystem::path path;
  TempDir() {
    std::random_device rd;
    path = std::filesystem::temp_directory_path() / ("a3syn_test_" + std::to_string(rd()) + std::to_string(rd()));
    std::filesystem::create_directories(path);
  }
  ~TempDir() {
    std::error_code ec;
    std::filesystem::remove_all(path, ec);
  }
  std::filesystem::path write(const std::string& name, const std::vector<std::uint8_t>& bytes) const {
    std::ofstream(path / name, std::ios::binary).write(reinterpret_cast<const char*>(bytes.data()),
                                                        static_cast<std::streamsize>(bytes.size()));
    return path / name;
  }
  std::filesystem::path write(const std::string& name, const std::string& text) const {
    return write(name, std::vector<std::uint8_t>(text.begin(), text.end()));
  }
};

//! A skinned two-joint strip: 4 vertices, 2 triangles, joints 1 (root) and 2 (child) under
//! node 0 that carries the mesh; float weights; inverse binds of the rest pose.
inline GltfFixture two_joint_strip() {
  GltfFixture f;
  const int pos = f.floats({0, 0, 0, 1, 0, 0, 0, 1, 0, 1, 1, 0}, "VEC3");
  const int idx = f.accessor(std::vector<std::uint16_t>{0, 1, 2, 2, 1, 3}, kUShort, "SCALAR");
  const int joints = f.accessor(std::vector<std::uint8_t>{0, 0, 0, 0, 0, 0, 0, 0, 1, 0, 0, 0, 1, 0, 0, 0}, kUByte, "VEC4");
  const int weights = f.floats({1, 0, 0, 0, 1, 0, 0, 0, 1, 0, 0, 0, 1, 0, 0, 0}, "VEC4");
  // Inverse binds: joint 1 at the origin, joint 2 at y = 1.
  const int ibm = f.floats({1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1,  //
                            1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, -1, 0, 1},
                           "MAT4");
  f.doc["meshes"] = {{{"name", "strip"},
                      {"primitives", {{{"attributes", {{"POSITION", pos}, {"JOINTS_0", joints}, {"WEIGHTS_0", weights}}},
                                       {"indices", idx}}}}}};
  f.doc["skins"] = {{{"joints", {1, 2}}, {"inverseBindMatrices", ibm}, {"skeleton", 1}}};
  f.doc["nodes"] = {{{"name", "body"}, {"mesh", 0}, {"skin", 0}},
                    {{"name", "root"}, {"children", {2}}},
                    {{"name", "tip"}, {"translation", {0, 1, 0}}}};
  f.doc["scenes"] = {{{"nodes", {0, 1}}}};
  f.doc["scene"] = 0;
  return f;
}

}  // namespace a3syn::test
