#pragma once
// Reading numbers and vectors out of JSON with one clear error style:
// InvalidInput "<what>: <what is wrong>".
#include <string>

#include <nlohmann/json_fwd.hpp>

#include "a3syn/core/math.h"

namespace a3syn {

//! j[key] as a finite number ("missing", "must be a number", "is not finite").
double json_number(const nlohmann::json& j, const std::string& key, const std::string& what);

//! j as an array of three finite numbers.
Vec3 json_vec3(const nlohmann::json& j, const std::string& what);

nlohmann::json vec3_json(const Vec3& v);

//! Whether j is an object whose j[key] is the string `expected` (a format tag, a run key).
//! Never throws: j.value(key, "") throws nlohmann's type_error when j[key] is no string, which
//! readers of damaged files must not let out.
bool json_string_is(const nlohmann::json& j, const std::string& key, const std::string& expected);

}  // namespace a3syn
