// a3syn demo -o DIR: the main job on the built-in example (rig and scene made in code).
// For now it poses the example quadruped with one of its clips in the example scene and
// writes the GLB; it grows into the full method as the pipeline lands.
#include <nlohmann/json.hpp>

#include "a3syn/asset/asset_edit.h"
#include "a3syn/examples/example_quadruped.h"
#include "a3syn/examples/example_scene.h"
#include "a3syn/asset/gltf_writer.h"
#include "a3syn/rig/rig_checks.h"
#include "a3syn/core/errors.h"
#include "a3syn/core/file_io.h"
#include "a3syn/rig/clip_sampling.h"
#include "a3syn/rig/forward_kinematics.h"
#include "a3syn/rig/lbs.h"
#include "a3syn/rig/posed_asset.h"
#include "a3syn/render/camera_ring.h"
#include "a3syn/core/image.h"
#include "a3syn/core/png_io.h"
#include "a3syn/render/shading.h"
#include "cli_util.h"

namespace a3syn::cli {

namespace {

//! The clip's pose at time t written into the rest TRS, so the file opens posed and the rig
//! stays editable (every joint is still a node an artist can rotate).
RiggedAsset freeze_pose(const RiggedAsset& a, const RigState& state) {
  RiggedAsset posed = a;
  for (std::size_t i = 0; i < posed.nodes.size(); ++i) {
    Node& n = posed.nodes[i];
    const LocalTransform& l = state.locals[i];
    if (l.use_matrix) continue;
    n.translation = l.translation;
    n.rotation = l.rotation;
    n.scale = l.scale;
    if (!state.morph_weights[i].empty()) n.weights = state.morph_weights[i];
  }
  return posed;
}

//! Rest pose (left) and the clip pose (right) in the scene, seen from the front-left, one
//! camera for both so the change reads at a glance.
Image render_before_after(const TriangleMesh& rest, const TriangleMesh& posed, const TriangleMesh& scene) {
  std::vector<Vec3> both = rest.vertices;
  both.insert(both.end(), posed.vertices.begin(), posed.vertices.end());
  const BoundingSphere sphere = bounding_sphere(both);
  RingOptions ring;
  ring.width = 480;
  ring.height = 360;
  const Camera camera = orbit_camera(sphere, 35.0, 20.0, 1.6 * fitting_distance(sphere, ring), ring);
  Image sheet(2 * ring.width, ring.height, 3, 255);
  paste(sheet, render_rgb({&rest, &scene}, camera, {}, 2), 0, 0);
  paste(sheet, render_rgb({&posed, &scene}, camera, {}, 2), ring.width, 0);
  return sheet;
}

}  // namespace

void register_demo(CLI::App& app) {
  auto* cmd = app.add_subcommand("demo", "pose the built-in quadruped in the built-in scene and write the results");
  static std::filesystem::path out = "demo-out";
  static std::string scene_name = "stairs";
  static std::string clip = "graze";
  static double time = 1.0;
  cmd->add_option("-o,--output", out, "output directory")->capture_default_str();
  cmd->add_option("--scene", scene_name, "built-in scene: meadow, stairs, box, chair, fence, tree")->capture_default_str();
  cmd->add_option("--clip", clip, "clip of the example rig: walk, graze, sit, jump")->capture_default_str();
  cmd->add_option("--time", time, "time in the clip, seconds")->capture_default_str();
  cmd->callback([] {
    info("building the example quadruped and the '" + scene_name + "' scene");
    const RiggedAsset rig = make_example_quadruped();
    const TriangleMesh scene = make_example_scene(scene_name);
    const std::vector<CheckResult> checks = check_rig(rig);
    if (any_failed(checks)) throw UnusableRig("the built-in quadruped failed its rig checks");
    const RigState state = sample_clip(rig, clip, time);

    RiggedAsset posed = freeze_pose(rig, state);
    RiggedAsset combined = asset_from_triangle_mesh(scene, "scene_" + scene_name);
    merge_assets(combined, posed);
    const std::filesystem::path glb = out / "demo.glb";
    write_gltf(combined, glb);
    char when[32];
    std::snprintf(when, sizeof when, "%.2f s", time);
    info("wrote " + glb.string() + " (scene + quadruped posed with '" + clip + "' at " + when + ")");
    write_gltf(rig, out / "quadruped_rest.glb");
    info("wrote " + (out / "quadruped_rest.glb").string());

    const SkinningData data = prepare_skinning(rig);
    const std::vector<int> order = topological_order(rig);
    const std::vector<Vec3> v = skin_asset(rig, data, order, state, Pose{});
    const TriangleMesh rest_mesh = posed_triangle_mesh(rig, data, skin_asset(rig, data, order, rest_state(rig), Pose{}));
    const TriangleMesh posed_mesh = posed_triangle_mesh(rig, data, v);
    write_png(out / "demo.png", render_before_after(rest_mesh, posed_mesh, scene));
    info("wrote " + (out / "demo.png").string() + " (rest pose left, '" + clip + "' right)");
    nlohmann::json summary = {{"scene", scene_name}, {"clip", clip}, {"time", time},
                              {"joints", rig.nodes.size()}, {"vertices", v.size()},
                              {"outputs", {"demo.glb", "quadruped_rest.glb", "demo.png"}}};
    write_json_file(out / "demo.json", summary);
    info("wrote " + (out / "demo.json").string());
  });
}

}  // namespace a3syn::cli
