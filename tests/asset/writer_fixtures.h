#pragma once
// Fixtures and helpers shared by the glTF writer and assimp tests: a small rig built in code
// and the Khronos validator run as a child process.
#include <sys/wait.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <numbers>
#include <string>
#include <vector>

#include "a3syn/asset/asset.h"
#include "support/shared_data.h"

namespace a3syn::test {

//! The cylinder: three influences per vertex with a repeated joint, UVs, a morph target.
inline Mesh two_bone_cylinder_mesh() {
  Mesh cyl;
  cyl.name = "cylinder";
  Primitive p;
  const int rings = 9, segs = 8;
  for (int r = 0; r < rings; ++r)
    for (int s = 0; s < segs; ++s) {
      const double phi = 2 * std::numbers::pi * s / segs, y = 0.1 + 2.0 * r / (rings - 1);
      p.positions.emplace_back(0.2 * std::cos(phi), y, 0.2 * std::sin(phi));
      p.normals.emplace_back(std::cos(phi), 0, std::sin(phi));
      const double t = std::clamp((y - 0.6) / 1.0, 0.0, 1.0);
      // Three influences with a repeated joint, to exercise merging and the 4-per-set layout.
      p.joints.insert(p.joints.end(), {0, 1, 0});
      p.weights.insert(p.weights.end(), {static_cast<float>(0.5 * (1 - t)), static_cast<float>(t),
                                         static_cast<float>(0.5 * (1 - t))});
    }
  p.influences_per_vertex = 3;
  p.texcoords.resize(1);
  for (const Vec3& v : p.positions)
    p.texcoords[0].emplace_back(std::atan2(v.z(), v.x()) / 6.3 + 0.5, v.y() / 2.1);
  for (int r = 0; r + 1 < rings; ++r)
    for (int s = 0; s < segs; ++s) {
      const int a0 = r * segs + s, a1 = r * segs + (s + 1) % segs;
      p.triangles.emplace_back(a0, a1 + segs, a1);
      p.triangles.emplace_back(a0, a0 + segs, a1 + segs);
    }
  MorphTarget bulge;
  for (const Vec3& v : p.positions) bulge.positions.push_back(Vec3(v.x(), 0, v.z()) * 0.3);
  p.targets.push_back(bulge);
  p.material = 0;
  cyl.primitives.push_back(p);
  cyl.default_weights = {0.25};

  return cyl;
}

//! The box riding bone1: vertex colours, material 1.
inline Mesh two_bone_box_mesh() {
  Mesh box;
  box.name = "box";
  Primitive b;
  for (int i = 0; i < 8; ++i)
    b.positions.emplace_back(i & 1 ? 0.1 : -0.1, i & 2 ? 0.1 : -0.1, i & 4 ? 0.1 : -0.1);
  const int faces[12][3] = {{0, 2, 1}, {1, 2, 3}, {4, 5, 6}, {5, 7, 6}, {0, 1, 4}, {1, 5, 4},
                            {2, 6, 3}, {3, 6, 7}, {0, 4, 2}, {2, 4, 6}, {1, 3, 5}, {3, 7, 5}};
  for (const auto& f : faces) b.triangles.emplace_back(f[0], f[1], f[2]);
  for (int i = 0; i < 8; ++i) b.colors.emplace_back(i & 1, (i >> 1) & 1, (i >> 2) & 1, 1.0);
  b.material = 1;
  box.primitives.push_back(b);

  return box;
}

//! A textured double-sided material (a decoded-only 4x4 checker) and a plain one.
inline void add_two_bone_materials(RiggedAsset& a) {
  Material m0;
  m0.name = "skin";
  m0.base_color_factor = Vec4(0.8, 0.7, 0.6, 1.0);
  m0.base_color_texture = 0;
  m0.double_sided = true;
  a.materials.push_back(m0);
  Material m1;
  m1.name = "box";
  a.materials.push_back(m1);
  Texture tex;
  tex.name = "checker";
  tex.width = tex.height = 4;
  std::vector<std::uint8_t> rgba;
  for (int y = 0; y < 4; ++y)
    for (int x = 0; x < 4; ++x) {
      const std::uint8_t c = (x + y) % 2 ? 230 : 40;
      rgba.insert(rgba.end(), {c, static_cast<std::uint8_t>(255 - c), 128, 255});
    }
  tex.rgba = share_bytes(std::move(rgba));
  a.textures.push_back(tex);
}

//! A clip with a channel of every kind: rotation, step translation, cubic scale, weights.
inline Clip two_bone_clip() {
  Clip clip;
  clip.name = "wave";
  AnimationSampler rot;
  rot.input = {0.0, 0.5, 1.0};
  rot.components = 4;
  for (double ang : {0.2, 0.9, -0.4}) {
    const Quat q(Eigen::AngleAxisd(ang, Vec3(0, 0, 1)));
    rot.output.insert(rot.output.end(), {q.x(), q.y(), q.z(), q.w()});
  }
  AnimationSampler tr;
  tr.input = {0.0, 0.6};
  tr.components = 3;
  tr.interpolation = Interpolation::Step;
  tr.output = {0, 0.1, 0, 0.05, 0.2, 0};
  AnimationSampler sc;
  sc.input = {0.0, 1.0};
  sc.components = 3;
  sc.interpolation = Interpolation::CubicSpline;
  sc.output = {0, 0, 0, 1, 1, 1, 0.5, 0, 0, 0, 0, 0, 1.2, 1.2, 1.2, 0, 0, 0};
  AnimationSampler mw;
  mw.input = {0.0, 1.0};
  mw.components = 1;
  mw.output = {0.0, 1.0};
  clip.samplers = {rot, tr, sc, mw};
  clip.channels = {{2, ChannelPath::Rotation, 0},
                   {1, ChannelPath::Translation, 1},
                   {4, ChannelPath::Scale, 2},
                   {3, ChannelPath::Weights, 3}};
  clip.duration = 1.0;
  return clip;
}

//! A two-bone cylinder (skinned, with one morph target and a clip of every channel kind), a
//! box riding the second bone, a material with a decoded-only texture and vertex colours.
inline RiggedAsset two_bone_fixture() {
  RiggedAsset a;
  a.nodes.resize(5);
  a.nodes[0].name = "root";
  a.nodes[0].children = {1, 3};
  a.nodes[1].name = "bone0";
  a.nodes[1].parent = 0;
  a.nodes[1].children = {2};
  a.nodes[1].translation = Vec3(0, 0.1, 0);
  a.nodes[2].name = "bone1";
  a.nodes[2].parent = 1;
  a.nodes[2].children = {4};
  a.nodes[2].translation = Vec3(0, 1, 0);
  a.nodes[2].rotation = Quat(Eigen::AngleAxisd(0.2, Vec3(0, 0, 1)));
  a.nodes[3].name = "cylinder";
  a.nodes[3].parent = 0;
  a.nodes[3].mesh = 0;
  a.nodes[3].skin = 0;
  a.nodes[4].name = "box";
  a.nodes[4].parent = 2;
  a.nodes[4].mesh = 1;
  a.nodes[4].translation = Vec3(0, 0.5, 0);
  a.nodes[4].scale = Vec3(1, 2, 0.5);
  a.roots = {0};

  // World rest transforms of the bones, for the inverse bind matrices.
  const Mat4 w0 = compose_trs(a.nodes[1].translation, a.nodes[1].rotation, a.nodes[1].scale);
  const Mat4 w1 = w0 * compose_trs(a.nodes[2].translation, a.nodes[2].rotation, a.nodes[2].scale);
  Skin skin;
  skin.name = "arm";
  skin.joints = {1, 2};
  skin.inverse_bind = {w0.inverse(), w1.inverse()};
  skin.skeleton = 0;
  a.skins.push_back(skin);

  a.meshes.push_back(two_bone_cylinder_mesh());
  a.meshes.push_back(two_bone_box_mesh());
  add_two_bone_materials(a);
  a.clips.push_back(two_bone_clip());
  return a;
}

struct ValidatorResult {
  bool available = false;
  std::string reason;  //!< why it is not available
  int exit_code = -1;
  std::string output;  //!< the validator's JSON summary
};

//! Runs tools/gltf-validate/validate.js on files (set up by scripts/setup.sh); with several
//! files the output has one JSON line per file, in order.
inline ValidatorResult run_gltf_validator(const std::vector<std::filesystem::path>& files) {
  ValidatorResult r;
  const std::filesystem::path tool = source_dir() / "tools" / "gltf-validate";
  if (!std::filesystem::exists(tool / "node_modules" / "gltf-validator")) {
    r.reason = "gltf-validator is not installed in " + tool.string() + " (run scripts/setup.sh)";
    return r;
  }
  if (std::system("command -v node >/dev/null 2>&1") != 0) {
    r.reason = "node is not on PATH (run scripts/setup.sh)";
    return r;
  }
  r.available = true;
  std::string cmd = "node '" + (tool / "validate.js").string() + "'";
  for (const auto& file : files) cmd += " '" + file.string() + "'";
  cmd += " 2>&1";
  FILE* pipe = popen(cmd.c_str(), "r");
  if (!pipe) {
    r.exit_code = -1;
    r.output = "popen failed";
    return r;
  }
  std::array<char, 4096> buf;
  while (std::fgets(buf.data(), buf.size(), pipe)) r.output += buf.data();
  const int status = pclose(pipe);
  r.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  return r;
}

inline ValidatorResult run_gltf_validator(const std::filesystem::path& file) {
  return run_gltf_validator(std::vector<std::filesystem::path>{file});
}

}  // namespace a3syn::test
