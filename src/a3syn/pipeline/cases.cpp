#include "a3syn/pipeline/cases.h"

#include <nlohmann/json.hpp>

#include "a3syn/core/errors.h"
#include "a3syn/core/file_io.h"
#include "a3syn/core/json_values.h"

namespace a3syn {
namespace {

using nlohmann::json;

double number(const json& j, const char* key, const std::string& where) {
  if (!j.contains(key) || !j[key].is_number())
    throw InvalidInput(where + ": '" + key + "' must be a number");
  return j[key].get<double>();
}

Vec3 vec3(const json& j, const char* key, const std::string& where) {
  if (!j.contains(key) || !j[key].is_array() || j[key].size() != 3)
    throw InvalidInput(where + ": '" + key + "' must be three numbers");
  Vec3 v;
  for (int k = 0; k < 3; ++k) {
    if (!j[key][k].is_number()) throw InvalidInput(where + ": '" + key + "' must be three numbers");
    v[k] = j[key][k].get<double>();
  }
  return v;
}

std::string text(const json& j, const char* key, const std::string& where) {
  if (!j.contains(key) || !j[key].is_string())
    throw InvalidInput(where + ": '" + key + "' must be a string");
  return j[key].get<std::string>();
}

//! The case object with this id; `where` gets "<file>: case '<id>'".
const json& find_case(const json& j, const std::filesystem::path& file, const std::string& id) {
  const std::string f = file.string();
  if (!json_string_is(j, "format", "a3syn-cases/1"))
    throw InvalidInput(f + ": not an a3syn-cases/1 file (missing or wrong 'format')");
  if (!j.contains("cases") || !j["cases"].is_array())
    throw InvalidInput(f + ": 'cases' must be an array");
  std::string known;
  for (const json& c : j["cases"]) {
    if (!c.is_object() || !c.contains("id") || !c["id"].is_string()) continue;
    if (c["id"].get<std::string>() == id) return c;
    known += (known.empty() ? "" : ", ") + c["id"].get<std::string>();
  }
  throw InvalidInput(f + ": no case '" + id + "' (cases: " + known + ")");
}

Similarity placement(const json& c, const char* which, const std::string& where) {
  if (!c.contains(which) || !c[which].is_object())
    throw InvalidInput(where + ": missing '" + which + "'");
  const json& p = c[which];
  const std::string pw = where + " " + which;
  const Vec3 t = vec3(p, "translation", pw);
  const double scale = number(p, "scale", pw);
  if (!(scale > 0)) throw InvalidInput(pw + ": 'scale' must be positive");
  return Similarity::from_yaw(scale, number(p, "yaw_deg", pw), t);
}

}  // namespace

CaseInputs read_case(const std::filesystem::path& file, const std::filesystem::path& root,
                     const std::string& id) {
  return case_from_json(read_json_file(file), file, root, id);
}

CaseTarget read_case_target(const std::filesystem::path& file, const std::string& id) {
  return case_target_from_json(read_json_file(file), file, id);
}

CaseInputs case_from_json(const json& j, const std::filesystem::path& file,
                          const std::filesystem::path& root, const std::string& id) {
  const json& c = find_case(j, file, id);
  const std::string where = file.string() + ": case '" + id + "'";
  CaseInputs out;
  out.id = id;
  out.object = root / text(c, "object", where);
  out.scene = root / text(c, "scene", where);
  out.prompt = text(c, "prompt", where);
  out.location = vec3(c, "location", where);
  out.initial = placement(c, "initial", where);
  return out;
}

CaseTarget case_target_from_json(const json& j, const std::filesystem::path& file,
                                 const std::string& id) {
  const json& c = find_case(j, file, id);
  const std::string where = file.string() + ": case '" + id + "' target";
  CaseTarget out;
  out.placement = placement(c, "target", file.string() + ": case '" + id + "'");
  if (!c["target"].contains("clip") || !c["target"]["clip"].is_string())
    throw InvalidInput(where + ": 'clip' must be a name");
  out.clip = c["target"]["clip"].get<std::string>();
  out.time = number(c["target"], "time", where);
  return out;
}

}  // namespace a3syn
