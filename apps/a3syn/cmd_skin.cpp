// a3syn skin ASSET [--clip NAME --time SECONDS] -o OUT.json: world-space vertices and joints
// in the format of shared/reference/*.json.
#include <nlohmann/json.hpp>

#include "a3syn/asset/load.h"
#include "a3syn/core/errors.h"
#include "a3syn/core/file_io.h"
#include "a3syn/rig/clip_sampling.h"
#include "a3syn/rig/forward_kinematics.h"
#include "a3syn/rig/lbs.h"
#include "a3syn/rig/posed_asset.h"
#include "cli_util.h"
#include "load_object.h"

namespace a3syn::cli {

void register_skin(CLI::App& app) {
  auto* cmd = app.add_subcommand(
      "skin", "write world-space vertices and joint positions at a clip time (JSON)");
  static std::filesystem::path path, out;
  static std::string clip;
  static double time = 0.0;
  cmd->add_option("ASSET", path, "glTF/GLB, FBX or COLLADA file")->required();
  cmd->add_option("--clip", clip, "animation clip name (default: the rest pose)");
  cmd->add_option("--time", time, "time in seconds within the clip")
      ->check(finite_in(0.0, 1e6))
      ->needs("--clip");
  cmd->add_option("-o,--output", out, "output JSON file")->required();
  cmd->callback([] {
    check_outputs({{"-o", out, {".json"}}}, {path});
    const RiggedAsset a = load_asset_logged(path);
    const RigState state = clip.empty() ? rest_state(a) : sample_clip(a, clip, time);
    const std::vector<int> order = topological_order(a);
    const SkinningData data = prepare_skinning(a);
    const Pose pose;
    const std::vector<Vec3> vertices = skin_asset(a, data, order, state, pose);
    const std::vector<Mat4> world = forward_kinematics(a, order, state, pose.rotations);
    nlohmann::json j = posed_reference_json(a, data, vertices, world);
    j["asset"] = path.filename().string();
    j["clip"] = clip.empty() ? nlohmann::json(nullptr) : nlohmann::json(clip);
    j["time"] = time;
    j["note"] =
        "world space, glTF Y-up; vertices in accessor order, primitives concatenated in order; "
        "joints = world translation of each skin joint node";
    write_json_file(out, j, -1);
    info("wrote " + out.string() + " (" + std::to_string(vertices.size()) + " vertices)");
  });
}

}  // namespace a3syn::cli
