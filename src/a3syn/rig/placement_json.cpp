#include "a3syn/rig/placement_json.h"

#include <nlohmann/json.hpp>

#include "a3syn/core/errors.h"
#include "a3syn/core/json_values.h"
#include "a3syn/rig/axis_angle.h"

namespace a3syn {

Similarity similarity_from_json(const nlohmann::json& j, const std::string& what) {
  if (!j.is_object()) throw InvalidInput(what + ": placement must be a JSON object");
  if (!j.contains("translation")) throw InvalidInput(what + ": missing \"translation\"");
  const Vec3 t = json_vec3(j["translation"], what + " translation");
  if (j.contains("scale") || j.contains("yaw_deg")) {
    const double s = json_number(j, "scale", what);
    if (!(s > 0)) throw InvalidInput(what + ": \"scale\" must be positive");
    return Similarity::from_yaw(s, j.contains("yaw_deg") ? json_number(j, "yaw_deg", what) : 0.0,
                                t);
  }
  Similarity T;
  T.translation = t;
  if (j.contains("rotation")) T.rotation = json_vec3(j["rotation"], what + " rotation");
  if (j.contains("log_scale")) T.log_scale = json_number(j, "log_scale", what);
  return T;
}

nlohmann::json similarity_to_json(const Similarity& T) {
  return {{"translation", vec3_json(T.translation)},
          {"rotation", vec3_json(normalized_axis_angle(T.rotation))},
          {"log_scale", T.log_scale}};
}

}  // namespace a3syn
