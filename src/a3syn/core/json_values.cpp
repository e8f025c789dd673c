#include "a3syn/core/json_values.h"

#include <cmath>
#include <nlohmann/json.hpp>

#include "a3syn/core/errors.h"

namespace a3syn {

double json_number(const nlohmann::json& j, const std::string& key, const std::string& what) {
  if (!j.is_object() || !j.contains(key)) throw InvalidInput(what + ": missing \"" + key + "\"");
  if (!j[key].is_number()) throw InvalidInput(what + ": \"" + key + "\" must be a number");
  const double v = j[key].get<double>();
  if (!std::isfinite(v)) throw InvalidInput(what + ": \"" + key + "\" is not finite");
  return v;
}

Vec3 json_vec3(const nlohmann::json& j, const std::string& what) {
  if (!j.is_array() || j.size() != 3) throw InvalidInput(what + ": expected an array of 3 numbers");
  Vec3 v;
  for (int k = 0; k < 3; ++k) {
    if (!j[k].is_number()) throw InvalidInput(what + ": expected numbers");
    v[k] = j[k].get<double>();
    if (!std::isfinite(v[k])) throw InvalidInput(what + ": value is not finite");
  }
  return v;
}

nlohmann::json vec3_json(const Vec3& v) { return nlohmann::json::array({v.x(), v.y(), v.z()}); }

bool json_string_is(const nlohmann::json& j, const std::string& key, const std::string& expected) {
  if (!j.is_object()) return false;
  const auto it = j.find(key);
  return it != j.end() && it->is_string() && it->get_ref<const std::string&>() == expected;
}

}  // namespace a3syn
