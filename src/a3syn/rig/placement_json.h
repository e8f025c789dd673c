#pragma once
// A placement (global similarity) in JSON: the one reader for PLACEMENT.json, the benchmark
// cases' `initial` / `target` and anything else that places an object.
#include <string>

#include <nlohmann/json_fwd.hpp>

#include "a3syn/rig/pose.h"

namespace a3syn {

//! {scale, yaw_deg (default 0), translation} (the cases' form, DESIGN.md 7) or
//! {translation, rotation (axis-angle, default 0), log_scale (default 0)}. Other keys are
//! ignored. InvalidInput "<what>: ..." for a missing translation, a bad number or a scale
//! that is not positive.
Similarity similarity_from_json(const nlohmann::json& j, const std::string& what);

//! {translation, rotation, log_scale}: read back by similarity_from_json.
nlohmann::json similarity_to_json(const Similarity& T);

}  // namespace a3syn
