#include "render_inputs.h"

#include <nlohmann/json.hpp>

#include "a3syn/asset/load.h"
#include "a3syn/core/errors.h"
#include "a3syn/core/file_io.h"
#include "a3syn/rig/clip_sampling.h"
#include "a3syn/rig/forward_kinematics.h"
#include "a3syn/rig/lbs.h"
#include "a3syn/rig/posed_asset.h"
#include "a3syn/scene/scene_mesh.h"

namespace a3syn::cli {
namespace {

TriangleMesh posed_mesh(const RiggedAsset& asset, const ObjectPlacement& p) {
  const SkinningData data = prepare_skinning(asset);
  const RigState state = p.clip.empty() ? rest_state(asset) : sample_clip(asset, p.clip, p.time);
  Pose pose;
  pose.global = p.placement;
  const std::vector<Vec3> v = skin_asset(asset, data, topological_order(asset), state, pose);
  return posed_triangle_mesh(asset, data, v);
}

double number(const nlohmann::json& j, const char* key, const std::string& where) {
  if (!j.contains(key) || !j[key].is_number())
    throw InvalidInput(where + ": '" + key + "' must be a number");
  return j[key].get<double>();
}

}  // namespace

TriangleMesh posed_object_mesh(const std::filesystem::path& path,
                               const ObjectPlacement& placement) {
  const RiggedAsset asset = load_asset(path);
  TriangleMesh mesh = posed_mesh(asset, placement);
  if (mesh.triangles.empty())
    throw InvalidInput(path.string() + ": the object has no triangles to render");
  return mesh;
}

TriangleMesh load_scene(const std::filesystem::path& path) { return a3syn::load_scene_mesh(path); }

CaseInputs read_case(const std::filesystem::path& file, const std::filesystem::path& root,
                     const std::string& id, bool target) {
  const nlohmann::json j = read_json_file(file);
  const std::string f = file.string();
  if (!j.is_object() || j.value("format", "") != "a3syn-cases/1")
    throw InvalidInput(f + ": not an a3syn-cases/1 file (missing or wrong 'format')");
  if (!j.contains("cases") || !j["cases"].is_array())
    throw InvalidInput(f + ": 'cases' must be an array");
  std::string known;
  for (const nlohmann::json& c : j["cases"]) {
    if (!c.is_object() || !c.contains("id") || !c["id"].is_string()) continue;
    if (c["id"].get<std::string>() != id) {
      known += (known.empty() ? "" : ", ") + c["id"].get<std::string>();
      continue;
    }
    const std::string where = f + ": case '" + id + "'";
    for (const char* key : {"object", "scene"})
      if (!c.contains(key) || !c[key].is_string())
        throw InvalidInput(where + ": '" + key + "' must be a path");
    const char* which = target ? "target" : "initial";
    if (!c.contains(which) || !c[which].is_object())
      throw InvalidInput(where + ": missing '" + which + "'");
    const nlohmann::json& p = c[which];
    const std::string pw = where + " " + which;
    if (!p.contains("translation") || !p["translation"].is_array() || p["translation"].size() != 3)
      throw InvalidInput(pw + ": 'translation' must be three numbers");
    Vec3 t;
    for (int k = 0; k < 3; ++k) {
      if (!p["translation"][k].is_number())
        throw InvalidInput(pw + ": 'translation' must be three numbers");
      t[k] = p["translation"][k].get<double>();
    }
    const double scale = number(p, "scale", pw);
    if (!(scale > 0)) throw InvalidInput(pw + ": 'scale' must be positive");
    CaseInputs out;
    out.object = root / c["object"].get<std::string>();
    out.scene = root / c["scene"].get<std::string>();
    out.placement.placement = Similarity::from_yaw(scale, number(p, "yaw_deg", pw), t);
    if (target) {
      if (!p.contains("clip") || !p["clip"].is_string())
        throw InvalidInput(pw + ": 'clip' must be a name");
      out.placement.clip = p["clip"].get<std::string>();
      out.placement.time = number(p, "time", pw);
    }
    return out;
  }
  throw InvalidInput(f + ": no case '" + id + "' (cases: " + known + ")");
}

}  // namespace a3syn::cli
