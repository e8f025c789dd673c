// Writes the seed corpora of the fuzz targets into OUTDIR/<target>/: files this program itself
// writes (the example rigs as .glb and .gltf, a small SDF grid, a TARGETS.json, placements, a
// cases file), so fuzzing starts from valid input without files from elsewhere. The assimp
// target's seeds are the example rigs and each GLB given after OUTDIR (scripts/fuzz.sh passes
// ../shared's small ones) exported by assimp as OBJ, PLY, FBX (binary and ASCII) and COLLADA,
// plus a few small hand-written OBJ and PLY files and the two rigs as the import's answer over
// the pipe (asset_wire.h); each starts with the byte that tells fuzz_assimp its format.
#include <assimp/scene.h>
#include <assimp/Exporter.hpp>
#include <assimp/Importer.hpp>
#include <filesystem>
#include <iostream>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "a3syn/asset/asset_wire.h"
#include "a3syn/asset/gltf_writer.h"
#include "a3syn/core/camera.h"
#include "a3syn/core/file_io.h"
#include "a3syn/examples/example_quadruped.h"
#include "a3syn/examples/example_scene.h"
#include "a3syn/optim/targets_io.h"
#include "a3syn/rig/placement_json.h"
#include "a3syn/rig/pose.h"
#include "a3syn/scene/scene_sdf.h"
#include "a3syn/scene/sdf_io.h"

namespace fs = std::filesystem;
using namespace a3syn;

namespace {

// fuzz_assimp.cpp's first byte: the index of the format in {obj, ply, fbx, dae}.
void write_assimp_seed(const fs::path& file, char format, const std::string& bytes) {
  write_file_atomic(file, std::string(1, format) + bytes);
}

// A GLB through assimp's glTF importer and its exporters; exports over 48 kB are left out
// (a big seed slows every execution of its mutants more than it adds: COLLADA and ASCII FBX
// of a whole scene parse at a few per second under ASan).
void export_assimp_seeds(const fs::path& glb, const fs::path& dir) {
  Assimp::Importer importer;
  const aiScene* scene = importer.ReadFile(glb.string(), 0);
  if (!scene) {
    std::cerr << "fuzz_seeds: assimp cannot read " << glb << ": " << importer.GetErrorString()
              << "\n";
    return;
  }
  struct Format {
    const char* id;
    const char* ext;
    char byte;
  };
  for (const Format& f :
       {Format{"obj", "obj", 0}, Format{"plyb", "ply", 1}, Format{"ply", "ply", 1},
        Format{"fbx", "fbx", 2}, Format{"fbxa", "fbx", 2}, Format{"collada", "dae", 3}}) {
    Assimp::Exporter exporter;
    const aiExportDataBlob* blob = exporter.ExportToBlob(scene, f.id);
    if (!blob || blob->size > 48000) continue;
    write_assimp_seed(dir / (glb.stem().string() + "." + f.id + "." + f.ext), f.byte,
                      std::string(static_cast<const char*>(blob->data), blob->size));
  }
}

// fuzz_gltf's seeds: the example rigs as GLB and as glTF with its buffer inline.
void write_gltf_seeds(const fs::path& dir, const RiggedAsset& cylinder,
                      const RiggedAsset& quadruped) {
  write_gltf(cylinder, dir / "cylinder.glb");
  write_gltf(cylinder, dir / "cylinder.gltf");
  write_gltf(quadruped, dir / "quadruped.glb");
}

// fuzz_sdf's seed: a small saved grid.
void write_sdf_seeds(const fs::path& dir) {
  SdfOptions so;
  so.resolution = 6;
  save_scene_sdf(dir / "box.sdf",
                 build_scene_sdf(make_box(Vec3(0, 0, 0), Vec3(1, 1, 1), Vec4(1, 1, 1, 1)), so),
                 "fuzz seed");
}

// fuzz_targets' seeds: a TARGETS file of the quadruped, a placement and a similarity.
void write_targets_seeds(const fs::path& dir, const RiggedAsset& quadruped) {
  const Articulation model(quadruped, rest_state(quadruped));
  TargetView view;
  view.camera = camera_from_fov(64, 48, 40.0);
  look_at(view.camera, Vec3(0, 1, 4), Vec3(0, 0.5, 0));
  for (int i = 0; i < 4; ++i) {
    VertexMatch m;
    m.vertex = 10 * i;
    m.pixel = Vec2(10.0 + i, 20.0 - i);
    m.score = 0.9;
    m.bone = i == 3 ? 1 : -1;
    view.matches.push_back(m);
  }
  write_json_file(dir / "targets.json", targets_to_json({view}, model));
  nlohmann::json placement = {{"scale", 1.5}, {"yaw_deg", 30}, {"translation", {0, 0, 1}}};
  placement["bones"][model.bone_name()[1]] = {0.1, 0.0, -0.2};
  write_json_file(dir / "placement.json", placement);
  write_json_file(dir / "similarity.json",
                  similarity_to_json(Similarity::from_yaw(2.0, 45.0, Vec3(1, 2, 3))));
}

// fuzz_cases' seed: a cases file of one case.
void write_cases_seeds(const fs::path& dir) {
  const nlohmann::json cases = {
      {"format", "a3syn-cases/1"},
      {"cases",
       {{{"id", "a"},
         {"object", "rigs/x.glb"},
         {"scene", "scenes/y.glb"},
         {"prompt", "a dog sits"},
         {"location", {0, 0, 0}},
         {"initial", {{"scale", 1}, {"yaw_deg", 0}, {"translation", {0, 0, 0}}}},
         {"target",
          {{"scale", 1.2},
           {"yaw_deg", 90},
           {"translation", {1, 0, 0}},
           {"clip", "Walk"},
           {"time", 0.5}}}}}}};
  write_json_file(dir / "cases.json", cases);
}

// fuzz_assimp's hand-written seeds: an OBJ quad, an ASCII and a binary PLY triangle.
void write_small_assimp_seeds(const fs::path& dir) {
  write_assimp_seed(dir / "quad.obj", 0,
                    "o quad\nv 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nvt 0 0\nvt 1 0\nvt 1 1\n"
                    "vn 0 0 1\ng g\nusemtl m\ns 1\nf 1/1/1 2/2/1 3/3/1 4/1/1\nf -1 -2 -3\n");
  write_assimp_seed(dir / "tri.ply", 1,
                    "ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\n"
                    "property float z\nproperty uchar red\nelement face 1\n"
                    "property list uchar int vertex_indices\nend_header\n0 0 0 255\n2 0 0 0\n"
                    "0 2 0 9\n3 0 1 2\n");
  std::string ply =
      "ply\nformat binary_little_endian 1.0\nelement vertex 3\nproperty float x\n"
      "property float y\nproperty float z\nelement face 1\n"
      "property list uchar int vertex_indices\nend_header\n";
  const float v[9] = {0, 0, 0, 1, 0, 0, 0, 1, 0};
  ply.append(reinterpret_cast<const char*>(v), sizeof v);
  ply.push_back(3);
  const int f[3] = {0, 1, 2};
  ply.append(reinterpret_cast<const char*>(f), sizeof f);
  write_assimp_seed(dir / "tri_binary.ply", 1, ply);
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 2) {
    std::cerr << "usage: fuzz_seeds OUTDIR [GLB...]\n";
    return 2;
  }
  const fs::path out = argv[1];
  const RiggedAsset cylinder = make_two_bone_cylinder();
  QuadrupedOptions small;
  const RiggedAsset quadruped = make_example_quadruped(small);
  write_gltf_seeds(out / "gltf", cylinder, quadruped);
  write_sdf_seeds(out / "sdf");
  write_targets_seeds(out / "targets", quadruped);
  write_cases_seeds(out / "cases");

  const fs::path assimp = out / "assimp";
  export_assimp_seeds(out / "gltf" / "cylinder.glb", assimp);
  export_assimp_seeds(out / "gltf" / "quadruped.glb", assimp);
  for (int i = 2; i < argc; ++i) export_assimp_seeds(argv[i], assimp);
  // fuzz_assimp's fifth format: the child's answer itself (asset_wire.h).
  for (const auto& [name, asset] :
       {std::pair<const char*, const RiggedAsset*>{"cylinder", &cylinder},
        {"quadruped", &quadruped}}) {
    const std::vector<std::uint8_t> wire = encode_asset(*asset);
    write_assimp_seed(assimp / (std::string(name) + ".wire"), 4,
                      std::string(wire.begin(), wire.end()));
  }
  write_small_assimp_seeds(assimp);
  return 0;
}
