// assimp import: FBX and COLLADA files written in the test by assimp's own exporter (from a
// GLB that the a3syn writer wrote and assimp's glTF importer read) load through
// read_with_assimp and skin like their source.
#include <gtest/gtest.h>

#include <assimp/postprocess.h>
#include <assimp/scene.h>
#include <assimp/Exporter.hpp>
#include <assimp/Importer.hpp>
#include <filesystem>
#include <iostream>
#include <map>

#include "a3syn/asset/asset_edit.h"
#include "a3syn/asset/asset_wire.h"
#include "a3syn/asset/assimp_child.h"
#include "a3syn/asset/assimp_reader.h"
#include "a3syn/asset/gltf_reader.h"
#include "a3syn/asset/gltf_writer.h"
#include "a3syn/core/bounding_box.h"
#include "a3syn/core/errors.h"
#include "a3syn/core/file_io.h"
#include "a3syn/rig/clip_sampling.h"
#include "a3syn/rig/forward_kinematics.h"
#include "a3syn/rig/lbs.h"
#include "support/sanitized.h"
#include "support/shared_data.h"
#include "writer_fixtures.h"

namespace a3syn {
namespace {

namespace fs = std::filesystem;

fs::path out_dir() {
  const fs::path d = test::binary_dir() / "test_out" / "assimp";
  fs::create_directories(d);
  return d;
}

std::vector<Vec3> skin(const RiggedAsset& a, const RigState& state) {
  return skin_asset(a, prepare_skinning(a), topological_order(a), state, Pose{});
}

//! The fixture as assimp's exporters can carry it: no morph targets (not exported) and a
//! clip of LINEAR rotation and translation keys only (the FBX importer re-interpolates
//! Euler curves, so the clip is compared at a key time, 0.5 s).
RiggedAsset exportable_fixture() {
  RiggedAsset a = test::two_bone_fixture();
  a.meshes[0].primitives[0].targets.clear();
  a.meshes[0].default_weights.clear();
  Clip& clip = a.clips[0];
  clip.samplers.resize(2);
  clip.samplers[1].interpolation = Interpolation::Linear;
  clip.samplers[1].input = {0.0, 0.5, 1.0};
  clip.samplers[1].output = {0, 0.1, 0, 0.05, 0.2, 0, 0, 0.3, 0.1};
  clip.channels = {{2, ChannelPath::Rotation, 0}, {1, ChannelPath::Translation, 1}};
  return a;
}

//! Exports `glb` with assimp (glTF importer, then the given exporter) to `out`.
//! Key times are rescaled to seconds first: assimp 5.2's FBX exporter writes ticks as if
//! they were seconds (the glTF importer counts milliseconds).
void assimp_convert(const fs::path& glb, const std::string& format, const fs::path& out,
                    bool animations) {
  Assimp::Importer importer;
  const aiScene* imported = importer.ReadFile(glb.string(), 0);
  ASSERT_NE(imported, nullptr) << importer.GetErrorString();
  aiScene* scene = const_cast<aiScene*>(imported);
  for (unsigned a = 0; a < scene->mNumAnimations; ++a) {
    aiAnimation* an = scene->mAnimations[a];
    const double tps = an->mTicksPerSecond > 0 ? an->mTicksPerSecond : 25.0;
    for (unsigned c = 0; c < an->mNumChannels; ++c) {
      aiNodeAnim* ch = an->mChannels[c];
      for (unsigned k = 0; k < ch->mNumPositionKeys; ++k) ch->mPositionKeys[k].mTime /= tps;
      for (unsigned k = 0; k < ch->mNumRotationKeys; ++k) ch->mRotationKeys[k].mTime /= tps;
      for (unsigned k = 0; k < ch->mNumScalingKeys; ++k) ch->mScalingKeys[k].mTime /= tps;
    }
    an->mDuration /= tps;
    an->mTicksPerSecond = 1.0;
  }
  // The importer keeps ownership; hiding the animations from the exporter is enough.
  const unsigned kept = scene->mNumAnimations;
  if (!animations) scene->mNumAnimations = 0;
  Assimp::Exporter exporter;
  const aiReturn rc = exporter.Export(scene, format, out.string());
  scene->mNumAnimations = kept;
  ASSERT_EQ(rc, AI_SUCCESS) << exporter.GetErrorString();
}

//! Formats re-index vertices (FBX splits them per corner), so vertices are compared through
//! a map: each loaded vertex to the source vertices at its rest position (within `tol`);
//! among coincident ones (seams) the best match in the second pose counts. Distances are
//! over the source's bounding-box diagonal; `unmatched_source` counts source vertices with
//! no loaded vertex within tol.
struct Match {
  double rest = 1e9, posed = 1e9;
  std::size_t unmatched_source = 0;
};

Match compare(const std::vector<Vec3>& got_rest, const std::vector<Vec3>& got_posed,
              const std::vector<Vec3>& src_rest, const std::vector<Vec3>& src_posed,
              double tol = 1e-4) {
  Match m;
  const double diag = std::max(bbox_diagonal(src_rest), 1e-12);
  const double tol2 = (tol * diag) * (tol * diag);
  std::vector<double> src_nearest(src_rest.size(), 1e300);
  double worst_rest = 0, worst_posed = 0;
  for (std::size_t i = 0; i < got_rest.size(); ++i) {
    double nearest = 1e300, posed_nearest = 0, best_posed = 1e300;
    for (std::size_t j = 0; j < src_rest.size(); ++j) {
      const double d = (got_rest[i] - src_rest[j]).squaredNorm();
      src_nearest[j] = std::min(src_nearest[j], d);
      const double p = (got_posed[i] - src_posed[j]).squaredNorm();
      if (d < nearest) {
        nearest = d;
        posed_nearest = p;
      }
      if (d <= tol2) best_posed = std::min(best_posed, p);
    }
    worst_rest = std::max(worst_rest, std::sqrt(nearest));
    worst_posed = std::max(worst_posed, std::sqrt(best_posed < 1e300 ? best_posed : posed_nearest));
  }
  m.rest = worst_rest / diag;
  m.posed = worst_posed / diag;
  m.unmatched_source = static_cast<std::size_t>(
      std::count_if(src_nearest.begin(), src_nearest.end(), [&](double d) { return d > tol2; }));
  return m;
}

void expect_skins_like_source(const RiggedAsset& src, const std::string& stem,
                              const std::string& format, const std::string& ext, bool expect_clip,
                              double t) {
  const fs::path glb = out_dir() / (stem + "_source.glb");
  write_gltf(src, glb);
  const fs::path file = out_dir() / (stem + ext);
  assimp_convert(glb, format, file, expect_clip);
  if (::testing::Test::HasFatalFailure()) return;
  const RiggedAsset got = read_with_assimp(file);
  ASSERT_FALSE(got.skins.empty()) << file;
  // What `a3syn convert` does with it: the GLB of an assimp import passes the validator.
  const fs::path converted = out_dir() / (stem + "_" + format + "_converted.glb");
  write_gltf(got, converted);
  const test::ValidatorResult v = test::run_gltf_validator(converted);
  if (v.available) {
    EXPECT_EQ(v.exit_code, 0) << v.output;
    std::cout << "[ " << format << " ] converted GLB validator: " << v.output.substr(0, 60) << "\n";
  }
  const std::vector<Vec3> src_rest = skin(src, rest_state(src));
  const std::vector<Vec3> got_rest = skin(got, rest_state(got));
  std::cout << "[ " << format << " ] " << got.nodes.size() << " nodes, " << got.skins.size()
            << " skins, " << got_rest.size() << " vertices (source " << src_rest.size() << "), "
            << got.clips.size() << " clips\n";
  Match m = compare(got_rest, got_rest, src_rest, src_rest);
  std::cout << "[ " << format << " ] rest pose: worst " << m.rest << " x diagonal, "
            << m.unmatched_source << " source vertices unmatched\n";
  EXPECT_LT(m.rest, 1e-4);
  EXPECT_EQ(m.unmatched_source, 0u);
  // An articulation by joint name checks weights and inverse binds beyond the rest pose.
  Pose src_pose, got_pose;
  src_pose.rotations.assign(src.nodes.size(), Vec3::Zero());
  got_pose.rotations.assign(got.nodes.size(), Vec3::Zero());
  // Only nodes whose names survive (FBX renames the root "RootNode").
  for (std::size_t i = 0; i < src.nodes.size(); ++i)
    for (std::size_t g = 0; g < got.nodes.size(); ++g)
      if (got.nodes[g].name == src.nodes[i].name) {
        src_pose.rotations[i] =
            0.4 * Vec3(std::sin(1.3 * i + 0.1), std::cos(0.7 * i + 0.4), std::sin(2.1 * i + 1.0))
                      .normalized();
        got_pose.rotations[g] = src_pose.rotations[i];
      }
  const SkinningData got_data = prepare_skinning(got), src_data = prepare_skinning(src);
  m = compare(
      got_rest, skin_asset(got, got_data, topological_order(got), rest_state(got), got_pose),
      src_rest, skin_asset(src, src_data, topological_order(src), rest_state(src), src_pose));
  std::cout << "[ " << format << " ] articulated by joint name: worst " << m.posed
            << " x diagonal\n";
  EXPECT_LT(m.posed, 1e-4);
  if (!src.clips.empty() && !got.clips.empty()) {
    const Clip& clip = src.clips[0];
    int gi = got.find_clip(clip.name);
    if (gi < 0) gi = 0;
    const std::vector<Vec3> got_posed = skin(got, sample_clip(got, got.clips[gi], t));
    const std::vector<Vec3> src_posed = skin(src, sample_clip(src, clip, t));
    m = compare(got_rest, got_posed, src_rest, src_posed);
    std::cout << "[ " << format << " ] clip '" << got.clips[gi].name << "' at " << t << " s: worst "
              << m.posed << " x diagonal\n";
    if (expect_clip) {
      EXPECT_LT(m.posed, 1e-4);
    }
  } else if (expect_clip) {
    ADD_FAILURE() << format << ": the clip did not survive export and import";
  }
}

// glTF ignores the transform of the node carrying a skinned mesh. assimp's glTF importer keeps
// the inverse binds as they are, and its FBX exporter then writes the mesh node's world
// matrix as the cluster Transform, so the FBX file means the skin moved by that matrix (FBX
// folds it into the bone offsets); its COLLADA exporter does not. read_with_assimp applies
// the offsets exactly as stored and ignores the mesh node, so it must reproduce each file's
// own meaning: FBX = the source with the node matrix baked into the bind positions.
TEST(AssimpReader, SkinnedMeshNodeTransformIsTakenFromTheOffsets) {
  RiggedAsset a = exportable_fixture();
  a.nodes[3].translation = Vec3(0.7, -0.3, 0.2);
  a.nodes[3].rotation = Quat(Eigen::AngleAxisd(0.5, Vec3(1, 0, 0)));
  expect_skins_like_source(a, "moved_mesh_node", "collada", ".dae", false, 0.5);
  // What the FBX means, written as a glTF-semantics asset.
  RiggedAsset baked = a;
  const Mat4 W = a.nodes[3].local_matrix();  // its parent (the root) is the identity
  for (Vec3& v : baked.meshes[0].primitives[0].positions)
    v = W.topLeftCorner<3, 3>() * v + W.topRightCorner<3, 1>();
  for (Vec3& n : baked.meshes[0].primitives[0].normals) n = W.topLeftCorner<3, 3>() * n;
  baked.nodes[3].translation = Vec3::Zero();
  baked.nodes[3].rotation = Quat::Identity();
  const fs::path glb = out_dir() / "moved_mesh_node_fbx_source.glb";
  write_gltf(a, glb);
  const fs::path file = out_dir() / "moved_mesh_node.fbx";
  assimp_convert(glb, "fbxa", file, true);
  const RiggedAsset got = read_with_assimp(file);
  const std::vector<Vec3> got_rest = skin(got, rest_state(got));
  const Match m =
      compare(got_rest, skin(got, sample_clip(got, got.clips.at(0), 0.5)),
              skin(baked, rest_state(baked)), skin(baked, sample_clip(baked, baked.clips[0], 0.5)));
  std::cout << "[ fbxa ] moved mesh node: rest " << m.rest << ", clip " << m.posed
            << " x diagonal\n";
  EXPECT_LT(m.rest, 1e-4);
  EXPECT_LT(m.posed, 1e-4);
  EXPECT_EQ(m.unmatched_source, 0u);
}

//! An FBX as another tool writes it: the fixture under a root with `file_from_gltf` (the file's
//! units and axes), exported by assimp as ASCII FBX, with the GlobalSettings properties in
//! `settings` and, unless `creator` is empty, the Creator replaced (assimp's exporter always
//! writes UnitScaleFactor 1 and Y up).
fs::path foreign_fbx(const std::string& stem, const Mat4& file_from_gltf,
                     const std::map<std::string, std::string>& settings,
                     const std::string& creator) {
  RiggedAsset a = exportable_fixture();
  add_root_transform(a, file_from_gltf, "file_units");
  // assimp's glTF importer makes a single root its scene root, whose transform its FBX
  // exporter drops: the units node goes one level down.
  add_root_transform(a, Mat4::Identity(), "scene");
  const fs::path glb = out_dir() / (stem + "_source.glb"), file = out_dir() / (stem + ".fbx");
  write_gltf(a, glb);
  assimp_convert(glb, "fbxa", file, true);
  std::string text = read_file_text(file);
  // Replaces the rest of the line after `starts` (the value after the last comma of a
  // property line, or a Creator's string).
  const auto set = [&](const std::string& starts, const std::string& value, bool last_field) {
    const std::size_t at = text.find(starts);
    if (at == std::string::npos) {
      ADD_FAILURE() << "no " << starts << " in " << file;
      return;
    }
    const std::size_t end = text.find('\n', at);
    const std::size_t from = last_field ? text.rfind(',', end) + 1 : at + starts.size();
    text.replace(from, end - from, last_field ? " " + value : value);
  };
  for (const auto& [key, value] : settings) set("P: \"" + key + "\",", value, true);
  if (!creator.empty()) set("Creator: ", "\"" + creator + "\"", false);
  write_file_atomic(file, text);
  return file;
}

//! Worst rest-pose distance of a read file from the fixture, over its diagonal.
double rest_error(const fs::path& file) {
  const RiggedAsset src = exportable_fixture(), got = read_with_assimp(file);
  const Match m = compare(skin(got, rest_state(got)), skin(got, rest_state(got)),
                          skin(src, rest_state(src)), skin(src, rest_state(src)));
  EXPECT_EQ(m.unmatched_source, 0u) << file;
  return m.rest;
}

// FBX coordinates are in UnitScaleFactor centimetres: Blender's exporter writes 1 and scales
// its objects by 100, as this file does; Maya and the FBX SDK write the same.
TEST(AssimpReader, FbxInCentimetresReadsInMetres) {
  const Mat4 cm = Vec4(100, 100, 100, 1).asDiagonal();
  const fs::path file = foreign_fbx("centimetres", cm, {{"UnitScaleFactor", "1"}},
                                    "FBX SDK/FBX Plugins version 2020.2");
  const double e = rest_error(file);
  std::cout << "[ fbxa ] centimetres: rest " << e << " x diagonal\n";
  EXPECT_LT(e, 1e-4);
}

// Inches (UnitScaleFactor 2.54) and Z up, front -Y (3ds Max's axes): the unit is the file's
// factor, not a fixed 1/100, and the axes turn the file back to glTF's +Y up.
TEST(AssimpReader, FbxInInchesWithZUpReadsInMetresWithYUp) {
  Mat4 file = Mat4::Identity();
  // glTF (x, y, z) is the file's (x, -z, y) in inches.
  file.topLeftCorner<3, 3>() << 1, 0, 0, 0, 0, -1, 0, 1, 0;
  file.topLeftCorner<3, 3>() *= 100.0 / 2.54;
  const fs::path path = foreign_fbx("inches_z_up", file,
                                    {{"UnitScaleFactor", "2.54"},
                                     {"UpAxis", "2"},
                                     {"FrontAxis", "1"},
                                     {"FrontAxisSign", "-1"},
                                     {"OriginalUnitScaleFactor", "2.54"}},
                                    "FBX SDK/FBX Plugins version 2020.2");
  const double e = rest_error(path);
  std::cout << "[ fbxa ] inches, Z up: rest " << e << " x diagonal\n";
  EXPECT_LT(e, 1e-4);
}

// assimp's exporter writes UnitScaleFactor 1 whatever the scene's units are (here metres, the
// glTF it read), so its files are read as stored: the other tests' fixtures keep their size,
// and this one keeps its factor 100.
TEST(AssimpReader, FbxWrittenByAssimpIsReadAsStored) {
  const Mat4 hundred = Vec4(100, 100, 100, 1).asDiagonal();
  const fs::path file = foreign_fbx("assimp_hundred", hundred, {}, "");
  const RiggedAsset src = exportable_fixture(), got = read_with_assimp(file);
  EXPECT_NEAR(bbox_diagonal(skin(got, rest_state(got))) / bbox_diagonal(skin(src, rest_state(src))),
              100.0, 1e-3);
}

int textured_materials(const RiggedAsset& a) {
  return static_cast<int>(
      std::count_if(a.materials.begin(), a.materials.end(), [&](const Material& m) {
        return m.base_color_texture >= 0 &&
               m.base_color_texture < static_cast<int>(a.textures.size()) &&
               a.textures[m.base_color_texture].width > 0;
      }));
}

// "fbxa" is ASCII FBX: assimp 5.2 cannot re-import its own binary FBX ("FBX-Tokenize ...
// block offset is out of range").
TEST(AssimpReader, FbxOfFixtureSkinsLikeTheSource) {
  expect_skins_like_source(exportable_fixture(), "fixture", "fbxa", ".fbx", true, 0.5);
}

// assimp 5.2's COLLADA exporter writes animations its importer rejects ("Unable to resolve
// library reference ..._matrix-input"), so the COLLADA file carries the rig without clips.
TEST(AssimpReader, ColladaOfFixtureSkinsLikeTheSource) {
  expect_skins_like_source(exportable_fixture(), "fixture", "collada", ".dae", false, 0.5);
}

TEST(AssimpReader, MaterialsAndTexturesSurviveFbxAndCollada) {
  const RiggedAsset src = exportable_fixture();
  for (const auto& [format, ext] :
       {std::pair<std::string, std::string>{"fbxa", ".fbx"}, {"collada", ".dae"}}) {
    SCOPED_TRACE(format);
    const fs::path glb = out_dir() / "materials_source.glb";
    write_gltf(src, glb);
    const fs::path file = out_dir() / ("materials" + ext);
    assimp_convert(glb, format, file, false);
    const RiggedAsset got = read_with_assimp(file);
    EXPECT_EQ(textured_materials(got), 1) << got.warnings.size() << " warnings";
    bool found = false;
    for (const Material& m : got.materials)
      if ((m.base_color_factor.head<3>() - src.materials[0].base_color_factor.head<3>()).norm() <
          1e-5)
        found = true;
    // COLLADA's diffuse is a colour or a texture, never both: only FBX keeps the factor.
    if (format == "fbxa") {
      EXPECT_TRUE(found) << "base colour factor lost";
    }
  }
}

TEST(AssimpReader, SharedFoxAsFbxSkinsLikeTheSource) {
  A3SYN_REQUIRE_SHARED();
  // Sanitized (CI's ASan + UBSan build), the brute-force vertex matching of Fox (5544 x 3778
  // vertices, three passes) took 138 s: the Khronos sample fox (about a third of the
  // vertices, also skinned with clips) goes the same way through FBX.
  const RiggedAsset src = read_gltf(test::shared_dir() / "assets" / "rigs" /
                                    (test::kSanitized ? "KhronosFox.glb" : "Fox.glb"));
  ASSERT_FALSE(src.clips.empty());
  // A key time of the first clip (Fox's channels share their key times).
  const auto& input = src.clips[0].samplers[0].input;
  expect_skins_like_source(src, "fox", "fbxa", ".fbx", true, input[input.size() / 2]);
}

// Morph targets (aiAnimMesh) and morph channels: assimp reads glTF itself, so the full
// fixture (morph with default weight 0.25, a weights channel) goes through read_with_assimp.
TEST(AssimpReader, MorphTargetsOfAGlbReadByAssimp) {
  const RiggedAsset src = test::two_bone_fixture();
  const fs::path glb = out_dir() / "morph_source.glb";
  write_gltf(src, glb);
  const RiggedAsset got = read_with_assimp(glb);
  std::size_t targets = 0;
  for (const Mesh& m : got.meshes)
    for (const Primitive& p : m.primitives) targets = std::max(targets, p.targets.size());
  EXPECT_EQ(targets, 1u);
  const std::vector<Vec3> src_rest = skin(src, rest_state(src));
  const std::vector<Vec3> got_rest = skin(got, rest_state(got));
  const Match m = compare(got_rest, got_rest, src_rest, src_rest);
  std::cout << "[ glb via assimp ] rest pose with morph weight 0.25: worst " << m.rest
            << " x diagonal\n";
  EXPECT_LT(m.rest, 1e-4);
  EXPECT_EQ(m.unmatched_source, 0u);
  bool weights_channel = false;
  for (const Clip& c : got.clips)
    for (const AnimationChannel& ch : c.channels)
      weights_channel = weights_channel || ch.path == ChannelPath::Weights;
  EXPECT_TRUE(weights_channel) << "morph animation lost";
}

TEST(AssimpReader, ObjAndPlyMeshesRideTheirNode) {
  const fs::path obj = out_dir() / "quad.obj";
  write_file_atomic(obj, std::string("v 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nf 1 2 3 4\n"));
  const RiggedAsset a = read_with_assimp(obj);
  ASSERT_EQ(a.meshes.size(), 1u);
  EXPECT_TRUE(a.skins.empty());
  EXPECT_EQ(a.meshes[0].primitives[0].triangles.size(), 2u);  // the quad, triangulated
  const std::vector<Vec3> v = skin(a, rest_state(a));
  ASSERT_EQ(v.size(), 4u);
  EXPECT_NEAR(bbox_diagonal(v), std::sqrt(2.0), 1e-12);
  const fs::path ply = out_dir() / "tri.ply";
  write_file_atomic(
      ply,
      std::string("ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\n"
                  "property float z\nelement face 1\nproperty list uchar int vertex_indices\n"
                  "end_header\n0 0 0\n2 0 0\n0 2 0\n3 0 1 2\n"));
  const RiggedAsset b = read_with_assimp(ply);
  ASSERT_EQ(b.meshes.size(), 1u);
  EXPECT_NEAR(bbox_diagonal(skin(b, rest_state(b))), std::sqrt(8.0), 1e-12);
}

// The import moved into a child process (assimp_child.h): for every shared rig and scene,
// exported by assimp as FBX, COLLADA, OBJ and PLY, the asset that comes back over the pipe is
// the one the same import gives in this process, field for field (equal encodings).
TEST(AssimpReader, ChildImportEqualsInProcessImportForTheSharedAssets) {
  A3SYN_REQUIRE_SHARED();
  std::vector<fs::path> glbs;
  for (const std::string& f : test::shared_manifest())
    if (fs::path(f).extension() == ".glb") glbs.push_back(test::shared_dir() / f);
  // Sanitized, every shared GLB in four formats, each imported twice, ran past ctest's 600 s:
  // the GLBs under 400 kB there (the small scenes and two rigs, KhronosFox and Dragon).
  if (test::kSanitized)
    std::erase_if(glbs, [](const fs::path& p) { return fs::file_size(p) >= 400'000; });
  ASSERT_FALSE(glbs.empty());
  std::size_t compared = 0, not_exported = 0, crashed = 0;
  for (const fs::path& glb : glbs)
    // ASCII FBX: assimp 5.2 cannot read back its own binary FBX of these ("block offset is
    // out of range"), nor its COLLADA animations ("Unable to resolve library reference").
    for (const auto& [format, ext, animations] :
         {std::tuple<std::string, std::string, bool>{"fbxa", ".fbx", true},
          {"collada", ".dae", false},
          {"obj", ".obj", false},
          {"ply", ".ply", false}}) {
      const fs::path dir = out_dir() / ("shared_" + glb.stem().string() + "_" + format);
      fs::create_directories(dir);
      const fs::path file = dir / (glb.stem().string() + ext);
      // assimp's exporter asserts on some of them (SceneCombiner.cpp:1353 for RobotExpressive):
      // exported in a child as well, and what it cannot write is left out.
      try {
        import_in_child(
            // Copies: clang 14 cannot capture structured bindings.
            [&glb, &file, format = format, animations = animations] {
              assimp_convert(glb, format, file, animations);
              return RiggedAsset{};
            },
            file.string());
      } catch (const InvalidInput& e) {
        std::cout << "[ child import ] not compared: " << e.what() << "\n";
        ++not_exported;
        continue;
      }
      // The child first: where assimp crashes (living_room as FBX: a SEGV, or a double free
      // in ~aiScene), it would take this process with it; that import cannot then run here.
      std::string in_process_error, child_error;
      std::vector<std::uint8_t> in_process, child;
      try {
        child = encode_asset(read_with_assimp(file));
      } catch (const InvalidInput& e) {
        child_error = e.what();
      }
      if (child_error.starts_with("assimp crashed")) {
        std::cout << "[ child import ] " << child_error << "\n";
        ++crashed;
        continue;
      }
      try {
        in_process = encode_asset(read_with_assimp_in_process(file));
      } catch (const InvalidInput& e) {
        in_process_error = e.what();
      }
      // Both fail or neither; not always with the same text: where assimp reads out of bounds
      // (living_room as FBX) its complaint depends on the heap it finds.
      EXPECT_EQ(child_error.empty(), in_process_error.empty())
          << file << "\nchild: " << child_error << "\nhere: " << in_process_error;
      if (!in_process_error.empty())
        std::cout << "[ child import ] both: " << in_process_error << "\n";
      EXPECT_TRUE(child == in_process) << file << ": the assets differ";
      compared += in_process_error.empty();
      fs::remove_all(dir);
    }
  std::cout << "[ child import ] " << compared << " of " << 4 * glbs.size()
            << " exports imported, each equal to the in-process import (" << not_exported
            << " not exported, " << crashed << " crashed assimp)\n";
  EXPECT_GT(compared, 3 * glbs.size());
}

TEST(AssimpReader, GarbageFbxIsInvalidInputNamingTheFile) {
  const fs::path file = out_dir() / "garbage.fbx";
  const std::string junk = "this is not an FBX file at all\n\x01\x02\x03";
  write_file_atomic(file, junk);
  try {
    read_with_assimp(file);
    ADD_FAILURE() << "no exception";
  } catch (const InvalidInput& e) {
    EXPECT_NE(std::string(e.what()).find(file.string()), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace a3syn
