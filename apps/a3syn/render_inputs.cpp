#include "render_inputs.h"

#include <nlohmann/json.hpp>

#include "a3syn/asset/load.h"
#include "a3syn/core/errors.h"
#include "a3syn/core/file_io.h"
#include "a3syn/optim/fit_pose.h"
#include "a3syn/optim/targets_io.h"
#include "a3syn/pipeline/cases.h"
#include "a3syn/rig/clip_sampling.h"
#include "a3syn/rig/posed_mesh.h"
#include "a3syn/scene/scene_mesh.h"
#include "load_object.h"

namespace a3syn::cli {

TriangleMesh posed_object_mesh(const std::filesystem::path& path, const ObjectPlacement& p) {
  const RiggedAsset asset = load_asset_logged(path);
  if (!p.result.empty() && !p.clip.empty())
    throw InvalidInput("--result is solved on the rest pose; drop --clip");
  const RigState state = p.clip.empty() ? rest_state(asset) : sample_clip(asset, p.clip, p.time);
  Pose pose;
  pose.global = p.placement;
  if (!p.result.empty()) {
    const Articulation model(asset, state, degrees_of_freedom(asset));
    pose = to_pose(model, parse_result(read_json_file(p.result), model, p.result.string()));
  }
  if (p.drop) {
    Pose articulated = pose;
    articulated.global = Similarity{};
    pose.global = place_object(posed_mesh(asset, state, articulated).vertices, *p.drop);
  }
  TriangleMesh mesh = posed_mesh(asset, state, pose);
  if (mesh.triangles.empty())
    throw InvalidInput(path.string() + ": the object has no triangles to render");
  return mesh;
}

TriangleMesh load_scene(const std::filesystem::path& path) { return a3syn::load_scene_mesh(path); }

CaseInputs read_case(const std::filesystem::path& file, const std::filesystem::path& root,
                     const std::string& id, bool target) {
  const a3syn::CaseInputs c = a3syn::read_case(file, root, id);
  CaseInputs out;
  out.object = c.object;
  out.scene = c.scene;
  out.placement.placement = c.initial;
  if (target) {
    const CaseTarget t = read_case_target(file, id);
    out.placement.clip = t.clip;
    out.placement.time = t.time;
    out.placement.placement = t.placement;
  }
  return out;
}

}  // namespace a3syn::cli
