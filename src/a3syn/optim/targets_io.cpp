#include "a3syn/optim/targets_io.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <nlohmann/json.hpp>
#include <numbers>

#include "a3syn/core/errors.h"
#include "a3syn/core/json_values.h"
#include "a3syn/rig/axis_angle.h"
#include "a3syn/rig/placement_json.h"

namespace a3syn {

namespace {

using nlohmann::json;

[[noreturn]] void fail(const std::string& what, const std::string& msg) {
  throw InvalidInput(what + ": " + msg);
}

//! An integer JSON value as a 64-bit number: get<int> would wrap 4294967296 to 0.
std::int64_t integer(const json& v) {
  return v.is_number_unsigned()
             ? static_cast<std::int64_t>(std::min<std::uint64_t>(v.get<std::uint64_t>(), INT64_MAX))
             : v.get<std::int64_t>();
}

//! An image side: a whole number of pixels, at most 65536 (no camera this program renders or
//! matches is larger; static_cast<int> of 1e10 was undefined).
int image_side(const json& j, const char* key, const std::string& what) {
  const double v = json_number(j, key, what);
  if (!(v >= 1 && v <= 65536) || v != std::floor(v))
    fail(what, std::string("camera \"") + key + "\" must be a whole number from 1 to 65536, not " +
                   j[key].dump());
  return static_cast<int>(v);
}

int bone_by_name_or_index(const json& b, const Articulation& m, const std::string& what) {
  if (b.is_number_integer()) {
    const std::int64_t i = integer(b);
    if (i < 0 || i >= m.bone_count())
      fail(what, "bone " + std::to_string(i) + " does not exist (the rig has " +
                     std::to_string(m.bone_count()) + " bones)");
    return i;
  }
  if (b.is_string()) {
    const std::string name = b.get<std::string>();
    for (int i = 0; i < m.bone_count(); ++i)
      if (m.bone_name()[i] == name) return i;
    fail(what, "bone \"" + name + "\" does not exist in the rig");
  }
  if (b.is_null()) return -1;
  fail(what, "a bone is a name, an index or null");
}

}  // namespace

Camera camera_from_json(const json& j, const std::string& what) {
  if (!j.is_object()) fail(what, "camera must be an object");
  const int w = image_side(j, "width", what), h = image_side(j, "height", what);
  if (j.contains("fov_y_deg")) {
    const double fov = json_number(j, "fov_y_deg", what);
    if (!(fov > 0 && fov < 180)) fail(what, "\"fov_y_deg\" must be between 0 and 180");
    Camera c = camera_from_fov(w, h, fov);
    if (!j.contains("eye") || !j.contains("target"))
      fail(what, "a fov camera needs \"eye\" and \"target\"");
    const Vec3 up = j.contains("up") ? json_vec3(j["up"], what + " up") : Vec3::UnitY();
    look_at(c, json_vec3(j["eye"], what + " eye"), json_vec3(j["target"], what + " target"), up);
    return c;
  }
  Camera c;
  c.width = w;
  c.height = h;
  c.fx = json_number(j, "fx", what);
  c.fy = json_number(j, "fy", what);
  c.cx = json_number(j, "cx", what);
  c.cy = json_number(j, "cy", what);
  if (!(c.fx > 0 && c.fy > 0)) fail(what, "focal lengths must be positive");
  if (!j.contains("R") || !j["R"].is_array() || j["R"].size() != 3)
    fail(what, "\"R\" must be 3 rows of 3 numbers");
  for (int r = 0; r < 3; ++r) c.R.row(r) = json_vec3(j["R"][r], what + " R").transpose();
  if ((c.R * c.R.transpose() - Mat3::Identity()).norm() > 1e-6 || c.R.determinant() < 0)
    fail(what, "\"R\" is not a rotation");
  if (!j.contains("t")) fail(what, "missing \"t\"");
  c.t = json_vec3(j["t"], what + " t");
  if (j.contains("near")) {
    // A near plane at 0 or behind the camera divides by zero depth in the projection.
    c.near = json_number(j, "near", what);
    if (!(c.near > 0)) fail(what, "\"near\" must be positive");
  }
  return c;
}

json camera_to_json(const Camera& c) {
  json R = json::array();
  for (int r = 0; r < 3; ++r) R.push_back(vec3_json(c.R.row(r).transpose()));
  return {{"width", c.width}, {"height", c.height},  {"fx", c.fx},
          {"fy", c.fy},       {"cx", c.cx},          {"cy", c.cy},
          {"R", R},           {"t", vec3_json(c.t)}, {"near", c.near}};
}

std::vector<TargetView> parse_targets(const json& j, const Articulation& m,
                                      const std::string& what) {
  if (!j.is_object()) fail(what, "targets must be a JSON object");
  if (j.contains("format") && j["format"] != "a3syn-targets/1")
    fail(what, "unknown format " + j["format"].dump() + " (expected \"a3syn-targets/1\")");
  if (!j.contains("views") || !j["views"].is_array()) fail(what, "missing \"views\" array");
  if (j["views"].empty()) fail(what, "\"views\" is empty");
  std::vector<TargetView> out;
  const int nv = static_cast<int>(m.vertex_count());
  for (std::size_t c = 0; c < j["views"].size(); ++c) {
    const json& jv = j["views"][c];
    const std::string w = what + ": view " + std::to_string(c);
    if (!jv.is_object()) fail(w, "a view must be an object");
    TargetView v;
    if (!jv.contains("camera")) fail(w, "missing \"camera\"");
    v.camera = camera_from_json(jv["camera"], w + " camera");
    if (!jv.contains("vertices") || !jv["vertices"].is_array())
      fail(w, "missing \"vertices\" array");
    if (!jv.contains("pixels") || !jv["pixels"].is_array()) fail(w, "missing \"pixels\" array");
    const json& jverts = jv["vertices"];
    const json& jpix = jv["pixels"];
    const std::size_t n = jverts.size();
    if (n == 0) fail(w, "view is empty (no vertices with target pixels)");
    if (jpix.size() != n)
      fail(w, "\"pixels\" has " + std::to_string(jpix.size()) + " entries for " +
                  std::to_string(n) + " vertices");
    const json* jscore = jv.contains("scores") ? &jv["scores"] : nullptr;
    const json* jbone = jv.contains("bones") ? &jv["bones"] : nullptr;
    if (jscore && (!jscore->is_array() || jscore->size() != n))
      fail(w, "\"scores\" must have one number per vertex");
    if (jbone && (!jbone->is_array() || jbone->size() != n))
      fail(w, "\"bones\" must have one entry per vertex");
    v.matches.resize(n);
    for (std::size_t i = 0; i < n; ++i) {
      const std::string wi = w + " match " + std::to_string(i);
      VertexMatch& mt = v.matches[i];
      if (!jverts[i].is_number_integer()) fail(wi, "vertex must be an integer");
      const std::int64_t vertex = integer(jverts[i]);
      if (vertex < 0 || vertex >= nv)
        fail(wi, "vertex " + std::to_string(vertex) + " out of range (the object has " +
                     std::to_string(nv) + " vertices)");
      mt.vertex = static_cast<int>(vertex);
      const json& p = jpix[i];
      if (!p.is_array() || p.size() != 2) fail(wi, "pixel must be [u, v]");
      for (int k = 0; k < 2; ++k) {
        // JSON has no NaN: writers emit null (or a string) for it.
        if (!p[k].is_number()) fail(wi, "pixel is not a finite number (" + p.dump() + ")");
        mt.pixel[k] = p[k].get<double>();
      }
      if (!std::isfinite(mt.pixel.x()) || !std::isfinite(mt.pixel.y()))
        fail(wi, "pixel is not finite");
      if (jscore) {
        if (!(*jscore)[i].is_number()) fail(wi, "score is not a number");
        mt.score = (*jscore)[i].get<double>();
      }
      if (jbone) mt.bone = bone_by_name_or_index((*jbone)[i], m, wi);
    }
    out.push_back(std::move(v));
  }
  return out;
}

json targets_to_json(const std::vector<TargetView>& views, const Articulation& m) {
  json jv = json::array();
  for (const TargetView& v : views) {
    json verts = json::array(), pix = json::array(), scores = json::array(), bones = json::array();
    bool any_bone = false;
    for (const VertexMatch& mt : v.matches) {
      verts.push_back(mt.vertex);
      pix.push_back({mt.pixel.x(), mt.pixel.y()});
      scores.push_back(mt.score);
      bones.push_back(mt.bone >= 0 ? json(m.bone_name()[mt.bone]) : json(nullptr));
      any_bone = any_bone || mt.bone >= 0;
    }
    json o = {{"camera", camera_to_json(v.camera)},
              {"vertices", verts},
              {"pixels", pix},
              {"scores", scores}};
    if (any_bone) o["bones"] = bones;
    jv.push_back(o);
  }
  return {{"format", "a3syn-targets/1"}, {"views", jv}};
}

bool is_result_json(const json& j) {
  if (!j.is_object() || !j.contains("format") || !j["format"].is_string()) return false;
  const std::string f = j["format"].get<std::string>();
  return f == "a3syn-fit/1" || f == "a3syn-result/1";
}

FitParameters parse_result(const json& j, const Articulation& m, const std::string& what) {
  if (!is_result_json(j))
    fail(what, "not a result (\"format\" must be a3syn-fit/1 or a3syn-result/1)");
  const bool fit = j["format"] == "a3syn-fit/1";
  const char* global = fit ? "global" : "T";
  if (!j.contains(global)) fail(what, std::string("missing \"") + global + "\"");
  // fit's "global" also states "scale" (= exp(log_scale)), which would read as the cases'
  // {scale, yaw_deg} form and drop the rotation.
  json g = j[global];
  if (g.is_object() && g.contains("log_scale")) g.erase("scale");
  FitParameters p = rest_parameters(m, similarity_from_json(g, what + " " + global));
  if (fit) {
    if (!j.contains("bones") || !j["bones"].is_array()) fail(what, "missing \"bones\" array");
    for (const json& b : j["bones"]) {
      if (!b.is_object() || !b.contains("name") || !b.contains("rotation"))
        fail(what, "a bone needs \"name\" and \"rotation\"");
      p.A[bone_by_name_or_index(b["name"], m, what)] = json_vec3(b["rotation"], what + " bone");
    }
  } else if (j.contains("A_bone_order") && j["A_bone_order"].is_array() &&
             static_cast<int>(j["A_bone_order"].size()) == m.bone_count()) {
    for (int b = 0; b < m.bone_count(); ++b)
      p.A[b] = json_vec3(j["A_bone_order"][b], what + " A_bone_order");
  } else if (j.contains("A") && j["A"].is_object()) {
    for (auto it = j["A"].begin(); it != j["A"].end(); ++it)
      p.A[bone_by_name_or_index(json(it.key()), m, what)] = json_vec3(it.value(), what + " A");
  } else {
    fail(what, "missing \"A_bone_order\" (one rotation per bone of this rig) or \"A\"");
  }
  // Bone translations by name: the model must have the same degrees of freedom.
  const json* jt = j.contains("bone_translations") ? &j["bone_translations"] : nullptr;
  if (jt && !jt->is_array()) fail(what, "\"bone_translations\" must be an array");
  for (const json& t : jt ? *jt : json::array()) {
    if (!t.is_object() || !t.contains("name") || !t.contains("body_lengths"))
      fail(what, "a bone translation needs \"name\" and \"body_lengths\"");
    const int b = bone_by_name_or_index(t["name"], m, what);
    const auto& tb = m.translated_bone();
    const auto k = std::find(tb.begin(), tb.end(), b);
    if (k == tb.end())
      fail(what, "bone \"" + m.bone_name()[b] +
                     "\" is translated in the result but has no translation here (give the "
                     "fit's --translate / --no-translate flags)");
    p.D[k - tb.begin()] = json_vec3(t["body_lengths"], what + " bone_translations");
  }
  return p;
}

FitParameters parse_placement(const json& j, const Articulation& m, const std::string& what) {
  if (is_result_json(j)) return parse_result(j, m, what);
  if (!j.is_object()) fail(what, "placement must be a JSON object");
  FitParameters p = rest_parameters(m, similarity_from_json(j, what));
  if (j.contains("bones")) {
    if (!j["bones"].is_object()) fail(what, "\"bones\" must map bone names to axis-angle vectors");
    for (auto it = j["bones"].begin(); it != j["bones"].end(); ++it) {
      const int b = bone_by_name_or_index(json(it.key()), m, what);
      p.A[b] = json_vec3(it.value(), what + " bone " + it.key());
    }
  }
  return p;
}

json fit_result_to_json(const FitResult& r, const Articulation& m) {
  json bones = json::array();
  for (int b = 0; b < m.bone_count(); ++b)
    bones.push_back({{"name", m.bone_name()[b]},
                     {"node", m.bone_node()[b]},
                     {"level", m.bone_level()[b]},
                     {"rotation", vec3_json(normalized_axis_angle(r.parameters.A[b]))},
                     {"angle_deg",
                      normalized_axis_angle(r.parameters.A[b]).norm() * 180.0 / std::numbers::pi}});
  json translations = json::array();
  for (int k = 0; k < m.translated_count() && k < static_cast<int>(r.parameters.D.size()); ++k) {
    const int b = m.translated_bone()[k];
    translations.push_back({{"name", m.bone_name()[b]},
                            {"node", m.bone_node()[b]},
                            {"body_lengths", vec3_json(r.parameters.D[k])},
                            {"local", vec3_json(m.translation_unit()[k] * r.parameters.D[k])}});
  }
  json log = json::array();
  for (const StepRecord& s : r.log)
    log.push_back({{"step", s.step},
                   {"total", s.terms.total},
                   {"bc", s.terms.bc},
                   {"rp", s.terms.rp},
                   {"sdf", s.terms.sdf},
                   {"angle_deg", s.bone_angle_deg}});
  const Similarity& T = r.parameters.T;
  return {{"format", "a3syn-fit/1"},
          {"status", r.diverged ? "diverged" : "done"},
          {"message", r.message},
          {"steps", r.steps_done},
          {"global",
           {{"translation", vec3_json(T.translation)},
            {"rotation", vec3_json(normalized_axis_angle(T.rotation))},
            {"log_scale", T.log_scale},
            {"scale", T.scale()}}},
          {"bones", bones},
          {"bone_translations", translations},
          {"terms",
           {{"total", r.terms.total},
            {"bc", r.terms.bc},
            {"rp", r.terms.rp},
            {"sdf", r.terms.sdf},
            {"tp", r.terms.tp},
            {"seam", r.terms.seam}}},
          {"max_seam_gap_percent", 100.0 * r.terms.seam_gap},
          {"log", log}};
}

json view_filter_to_json(const std::vector<double>& losses, const ViewFilterResult* filter) {
  json views = json::array();
  for (std::size_t c = 0; c < losses.size(); ++c)
    views.push_back(
        {{"initial_bc", losses[c]}, {"kept", filter ? bool(filter->kept.at(c)) : true}});
  return views;
}

}  // namespace a3syn
