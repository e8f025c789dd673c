#pragma once
// The fit's own files (docs/targets_format.md): TARGETS.json (per view a camera and per
// visible vertex a target pixel with a score), PLACEMENT.json (the initial similarity and
// optional initial bone rotations) and RESULT.json.
#include <string>
#include <vector>

#include <nlohmann/json_fwd.hpp>

#include "a3syn/optim/fit.h"
#include "a3syn/optim/view_filter.h"

namespace a3syn {

//! One view as read from TARGETS.json, before the bone correspondence.
struct TargetView {
  Camera camera;
  std::vector<VertexMatch> matches;
};

//! Parses "a3syn-targets/1". Bone names resolve against model.bone_name(). InvalidInput naming
//! `what` and the view for: a missing or malformed field, arrays of different lengths, a bone
//! that does not exist, a non-finite pixel, an empty view, no views at all.
std::vector<TargetView> parse_targets(const nlohmann::json& j, const Articulation& model,
                                      const std::string& what);

//! The camera object of a view: either intrinsics + extrinsics {width, height, fx, fy, cx, cy,
//! R (3x3 rows, world -> camera), t} or {width, height, fov_y_deg, eye, target, up?}.
Camera camera_from_json(const nlohmann::json& j, const std::string& what);
nlohmann::json camera_to_json(const Camera& c);

//! Views and matches in the TARGETS.json layout (the inverse of parse_targets).
nlohmann::json targets_to_json(const std::vector<TargetView>& views, const Articulation& model);

//! PLACEMENT.json: {scale, yaw_deg, translation} (the benchmark cases' `initial`) or
//! {translation, rotation (axis-angle), log_scale}; optional "bones": {name: [ax, ay, az]}.
//! A result (is_result_json) is read by parse_result: a fit can start where another ended.
FitParameters parse_placement(const nlohmann::json& j, const Articulation& model,
                              const std::string& what);

//! The solved parameters of a result: `a3syn fit`'s RESULT.json ("a3syn-fit/1": global,
//! bones by name, bone_translations by name) or the pipeline's result.json ("a3syn-result/1":
//! T, A_bone_order or A by name). InvalidInput naming `what` for another format, a bone the
//! rig lacks, or a translated bone that the model gives no translation (other DOF flags).
FitParameters parse_result(const nlohmann::json& j, const Articulation& model,
                           const std::string& what);

//! True for a JSON object that parse_result reads (its "format" names a result).
bool is_result_json(const nlohmann::json& j);

//! RESULT.json of a fit (without "views", which the caller's view filter knows).
nlohmann::json fit_result_to_json(const FitResult& r, const Articulation& model);

//! RESULT.json's "views": per view {initial_bc, kept}; one per loss, all kept when filter is
//! null (no filter ran).
nlohmann::json view_filter_to_json(const std::vector<double>& losses,
                                   const ViewFilterResult* filter);

}  // namespace a3syn
