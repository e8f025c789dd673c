#include "a3syn/optim/targets_io.h"

#include <cmath>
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

int bone_by_name_or_index(const json& b, const Articulation& m, const std::string& what) {
  if (b.is_number_integer()) {
    const int i = b.get<int>();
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
  const int w = static_cast<int>(json_number(j, "width", what)),
            h = static_cast<int>(json_number(j, "height", what));
  if (j.contains("fov_y_deg")) {
    Camera c = camera_from_fov(w, h, json_number(j, "fov_y_deg", what));
    if (!j.contains("eye") || !j.contains("target"))
      fail(what, "a fov camera needs \"eye\" and \"target\"");
    const Vec3 up = j.contains("up") ? json_vec3(j["up"], what + " up") : Vec3::UnitY();
    look_at(c, json_vec3(j["eye"], what + " eye"), json_vec3(j["target"], what + " target"), up);
    return c;
  }
  if (w <= 0 || h <= 0) fail(what, "camera size must be positive");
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
  if (j.contains("near")) c.near = json_number(j, "near", what);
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
      mt.vertex = jverts[i].get<int>();
      if (mt.vertex < 0 || mt.vertex >= nv)
        fail(wi, "vertex " + std::to_string(mt.vertex) + " out of range (the object has " +
                     std::to_string(nv) + " vertices)");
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

FitParameters parse_placement(const json& j, const Articulation& m, const std::string& what) {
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
