// Writes the seed corpora of the fuzz targets into OUTDIR/<target>/: files this program itself
// writes (the example rigs as .glb and .gltf, a small SDF grid, a TARGETS.json, placements, a
// cases file), so fuzzing starts from valid input without files from elsewhere.
// scripts/fuzz.sh adds small assets from ../shared when present.
#include <filesystem>
#include <iostream>
#include <nlohmann/json.hpp>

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

int main(int argc, char** argv) {
  if (argc != 2) {
    std::cerr << "usage: fuzz_seeds OUTDIR\n";
    return 2;
  }
  const fs::path out = argv[1];
  const RiggedAsset cylinder = make_two_bone_cylinder();
  QuadrupedOptions small;
  const RiggedAsset quadruped = make_example_quadruped(small);
  write_gltf(cylinder, out / "gltf" / "cylinder.glb");
  write_gltf(cylinder, out / "gltf" / "cylinder.gltf");
  write_gltf(quadruped, out / "gltf" / "quadruped.glb");

  SdfOptions so;
  so.resolution = 6;
  save_scene_sdf(out / "sdf" / "box.sdf",
                 build_scene_sdf(make_box(Vec3(0, 0, 0), Vec3(1, 1, 1), Vec4(1, 1, 1, 1)), so),
                 "fuzz seed");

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
  write_json_file(out / "targets" / "targets.json", targets_to_json({view}, model));
  nlohmann::json placement = {{"scale", 1.5}, {"yaw_deg", 30}, {"translation", {0, 0, 1}}};
  placement["bones"][model.bone_name()[1]] = {0.1, 0.0, -0.2};
  write_json_file(out / "targets" / "placement.json", placement);
  write_json_file(out / "targets" / "similarity.json",
                  similarity_to_json(Similarity::from_yaw(2.0, 45.0, Vec3(1, 2, 3))));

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
  write_json_file(out / "cases" / "cases.json", cases);
  return 0;
}
