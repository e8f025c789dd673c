// a3syn apply ASSET RESULT.json -o posed.glb [--scene SCENE] [--keep-clips]: a solved pose
// (RESULT.json of `a3syn fit` or the pipeline's result.json) written into the asset so that
// Blender opens it in that pose, rig editable, scene beside it (pipeline/posed_glb.h).
#include <memory>
#include <nlohmann/json.hpp>

#include "a3syn/core/errors.h"
#include "a3syn/core/file_io.h"
#include "a3syn/optim/fit_pose.h"
#include "a3syn/optim/targets_io.h"
#include "a3syn/pipeline/posed_glb.h"
#include "a3syn/rig/posed_mesh.h"
#include "a3syn/scene/scene_mesh.h"
#include "cli_util.h"
#include "commands.h"
#include "dof_flags.h"
#include "load_object.h"
#include "placement_flags.h"

namespace a3syn::cli {
namespace {

struct ApplyArgs {
  std::string asset, result, scene, pose_name = "a3syn_pose";
  std::filesystem::path out;
  bool keep_clips = false;
  DegreesOfFreedomOptions dof;
};

void run_apply(const ApplyArgs& a) {
  check_outputs({{"-o", a.out, {".glb", ".gltf"}}}, {a.asset, a.result, a.scene});
  const RiggedAsset asset = load_object(a.asset);
  if (asset.skins.empty()) throw UnusableRig(a.asset + ": the asset has no skin, nothing to pose");
  const Articulation model(asset, rest_state(asset), degrees_of_freedom(asset, a.dof));
  const Pose pose = to_pose(model, parse_result(read_json_file(a.result), model, a.result));
  PosedGlbOptions o;
  o.pose_name = a.pose_name;
  o.keep_clips = a.keep_clips;
  std::unique_ptr<TriangleMesh> scene;
  if (!a.scene.empty()) {
    scene = std::make_unique<TriangleMesh>(load_scene_mesh(a.scene));
    warn_size_mismatch(posed_mesh(asset, rest_state(asset), pose).vertices, scene->vertices);
    o.scene = scene.get();
    o.scene_name = std::filesystem::path(a.scene).stem().string();
  }
  write_posed_glb(asset, rest_state(asset), pose, a.out, o);
  info("wrote " + a.out.string());
}

}  // namespace

void register_apply(CLI::App& app) {
  auto a = std::make_shared<ApplyArgs>();
  CLI::App* cmd = app.add_subcommand(
      "apply", "write a solved pose (RESULT.json) into the asset: a GLB that opens in that pose");
  cmd->add_option("ASSET", a->asset,
                  "rigged asset the result was solved for, or \"example\" (built-in quadruped)")
      ->required();
  cmd->add_option("RESULT", a->result, "RESULT.json of a3syn fit, or result.json of a3syn pose")
      ->required();
  cmd->add_option("-o,--output", a->out, "posed .glb (or .gltf)")->required();
  cmd->add_option("--scene", a->scene,
                  "scene mesh written beside the rig in the same file (not parented to it)");
  cmd->add_flag("--keep-clips", a->keep_clips,
                "keep the asset's animation clips after the one-key pose action");
  cmd->add_option("--pose-name", a->pose_name, "name of the one-key pose action")
      ->capture_default_str();
  add_dof_flags(cmd, a->dof);
  cmd->callback([a] { run_apply(*a); });
}

}  // namespace a3syn::cli
