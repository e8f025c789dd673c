#include "a3syn/pipeline/outputs.h"

#include <chrono>
#include <cmath>
#include <numbers>
#include <sstream>

#include "a3syn/core/file_io.h"
#include "a3syn/core/format.h"
#include "a3syn/core/png_io.h"
#include "a3syn/optim/convergence_plot.h"
#include "a3syn/pipeline/posed_glb.h"
#include "a3syn/pipeline/records.h"
#include "a3syn/pipeline/report_viewer.h"
#include "a3syn/render/camera_ring.h"
#include "a3syn/render/shading.h"
#include "a3syn/rig/axis_angle.h"
#include "a3syn/rig/posed_asset.h"
#include "a3syn/rig/posed_mesh.h"

namespace a3syn {
namespace {

using nlohmann::json;

std::string esc(const std::string& s) {
  std::string o;
  for (char c : s) {
    if (c == '<')
      o += "&lt;";
    else if (c == '>')
      o += "&gt;";
    else if (c == '&')
      o += "&amp;";
    else if (c == '"')
      o += "&quot;";
    else
      o += c;
  }
  return o;
}

std::string img(const std::string& src, const std::string& caption, int width = 256) {
  return "<figure><img src=\"" + esc(src) + "\" width=\"" + std::to_string(width) +
         "\"><figcaption>" + esc(caption) + "</figcaption></figure>";
}

std::string num(const json& j, const char* key, const char* f = "%.4g") {
  if (!j.contains(key) || !j[key].is_number()) return "-";
  return format(f, j[key].get<double>());
}

}  // namespace

Camera report_camera(const TriangleMesh& rest, const TriangleMesh& solved, const json& view,
                     int size, Vec3* target) {
  std::vector<Vec3> both = rest.vertices;
  both.insert(both.end(), solved.vertices.begin(), solved.vertices.end());
  const BoundingSphere sphere = bounding_sphere(both);
  RingOptions ring;
  ring.width = ring.height = size;
  const double az = view.value("azimuth_deg", 30.0), el = view.value("elevation_deg", 25.0);
  if (target) *target = sphere.center;
  return orbit_camera(sphere, az, el, fitting_distance(sphere, ring), ring);
}

json result_json(const PipelineResult& r, const PreparedScene& job, const JobDescription& d) {
  const RiggedAsset& asset = *job.asset;
  const std::vector<int> bones = skin_joint_nodes(asset);
  json A = json::object();
  std::map<int, std::string> key;  // node -> its key in A (name, or node_N when not unique)
  for (std::size_t b = 0; b < bones.size() && b < r.parameters.A.size(); ++b) {
    const Vec3 a = normalized_axis_angle(r.parameters.A[b]);
    std::string name = asset.nodes[bones[b]].name;
    if (name.empty() || A.contains(name)) name = "node_" + std::to_string(bones[b]);
    A[name] = {a.x(), a.y(), a.z()};
    key[bones[b]] = name;
  }
  // Bone translations as the offsets posed.glb adds to the nodes' rest translations.
  json translations = json::object();
  for (int n : r.translated_nodes)
    if (n >= 0 && static_cast<std::size_t>(n) < r.pose.translations.size()) {
      const Vec3& d = r.pose.translations[n];
      const auto it = key.find(n);
      translations[it != key.end() ? it->second : "node_" + std::to_string(n)] = {d.x(), d.y(),
                                                                                  d.z()};
    }
  // result.json is for readers: every rotation with its angle in [0, pi] (rig/axis_angle.h).
  FitParameters written = r.parameters;
  for (Vec3& a : written.A) a = normalized_axis_angle(a);
  written.T.rotation = normalized_axis_angle(written.T.rotation);
  const json params = to_json(written);
  json seeds = json::array();
  for (const json& s : r.stages) {
    const std::string name = s.value("name", "");
    if (s.contains("proposals"))
      for (const json& p : s["proposals"]) seeds.push_back({{"stage", name}, {"seed", p["seed"]}});
    if (s.contains("attempts"))
      for (const json& p : s["attempts"]) seeds.push_back({{"stage", name}, {"seed", p["seed"]}});
  }
  json views = json::object();
  for (const json& s : r.stages)
    views[s.value("name", "")] = s.contains("view") ? s["view"] : s.value("views", json());
  std::vector<std::string> warnings = d.warnings;
  warnings.insert(warnings.end(), r.warnings.begin(), r.warnings.end());
  return {{"format", "a3syn-result/1"},
          {"object", d.object},
          {"scene", d.scene},
          {"prompt", d.prompt},
          {"case", d.case_id},
          {"status", r.problems.empty() ? "ok" : "failed"},
          {"problems", r.problems},
          {"placement", d.placement},
          {"A", A},
          {"A_bone_order", params["A"]},
          {"T", params["T"]},
          {"translations", translations},
          {"D_translated_order", params.value("D", json::array())},
          {"losses", to_json(r.terms)},
          {"metrics",
           {{"non_collision", r.metrics.non_collision},
            {"contact", r.metrics.contact},
            {"seam_gap_percent", 100.0 * r.terms.seam_gap},
            {"clip_score", r.clip_score.is_null() ? json() : r.clip_score["mean"]}}},
          {"clip_score", r.clip_score},
          {"backends", d.backends},
          {"seeds", seeds},
          {"views", views},
          {"clip_choice", r.proposal},
          {"settle", r.settle},
          {"options", d.options},
          {"warnings", warnings},
          {"stages", r.stages}};
}

json timings_json(const PipelineResult& r, const JobDescription& d) {
  json seconds = json::object();
  for (const auto& [k, v] : d.seconds) seconds[k] = v;
  for (const auto& [k, v] : r.seconds) seconds[k] = v;
  return {{"format", "a3syn-timings/1"}, {"seconds", seconds}};
}

void write_outputs(const std::filesystem::path& dir, const PipelineResult& r,
                   const PreparedScene& job, const JobDescription& d, const PipelineOptions& o,
                   const ReportOptions& report) {
  const auto t0 = std::chrono::steady_clock::now();
  const RiggedAsset& asset = *job.asset;
  PosedGlbOptions glb;
  glb.scene = job.scene;
  write_posed_glb(asset, rest_state(asset), r.pose, dir / "posed.glb", glb);
  // The object as dropped, for the viewer's toggle (the scene is in posed.glb once).
  Pose dropped;
  dropped.global = job.placement;
  write_posed_glb(asset, rest_state(asset), dropped, dir / "initial.glb");
  const TriangleMesh solved = posed_mesh(asset, rest_state(asset), r.pose);
  const json view =
      r.stages.empty() ? json::object() : r.stages.front().value("view", json::object());
  Vec3 target;
  const Camera cam = report_camera(job.rest, solved, view, o.image_size, &target);
  write_png(dir / "views" / "initial.png", render_rgb({&job.rest, job.scene}, cam, {}, 2));
  write_png(dir / "views" / "final.png", render_rgb({&solved, job.scene}, cam, {}, 2));
  if (!r.log.empty()) {
    PlotOptions plot;
    plot.title = "convergence: stage 1, then the stage-2 rounds";
    for (int node : skin_joint_nodes(asset)) plot.bone_names.push_back(asset.nodes[node].name);
    int first = 0;  // the stages' logs follow each other in r.log (pipeline.h)
    for (const json& s : r.stages) {
      std::string name = s.value("name", "");
      if (name.rfind("stage2_round", 0) == 0) name = "round " + name.substr(12);
      if (name == "stage1") name = "stage 1";
      plot.phases.emplace_back(first, name);
      first += s.value("steps_done", 0);
    }
    write_png(dir / "convergence.png", plot_bone_angles(r.log, plot));
  }
  ReportViewerFiles files;
  files.posed_glb = dir / "posed.glb";
  files.initial_glb = dir / "initial.glb";
  files.scene_node = glb.scene_name;
  const std::string no_viewer = write_report_viewer(dir, report.three_dir, files, cam, target);
  JobDescription timed = d;
  timed.seconds["outputs"] =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  json result = result_json(r, job, d);
  if (!r.log.empty()) result["convergence_plot"] = "convergence.png";
  result["viewer"] =
      no_viewer.empty() ? json{{"path", "viewer/"}} : json{{"unavailable", no_viewer}};
  const json timings = timings_json(r, timed);
  write_json_file(dir / "result.json", result);
  write_json_file(dir / "timings.json", timings);
  write_file_atomic(dir / "report.html", report_html(result, timings));
}

namespace {

// The report's sections, in the paper's order: header, input and result, stage 1, each
// stage-2 round, the 3D viewer, convergence, bone rotations, run details.
void report_head(std::ostringstream& h, const json& res) {
  h << "<!doctype html><html><head><meta charset=\"utf-8\"><title>a3syn: "
    << esc(res.value("prompt", "")) << "</title><style>body{font-family:sans-serif;margin:2em;"
    << "max-width:1200px}figure{display:inline-block;margin:4px;text-align:center}"
    << "figcaption{font-size:12px}table{border-collapse:collapse}td,th{border:1px solid #ccc;"
    << "padding:2px 6px;font-size:13px}</style></head><body>\n";
  h << "<h1>" << esc(res.value("prompt", "")) << "</h1>\n<p>object <code>"
    << esc(res.value("object", "")) << "</code> in scene <code>" << esc(res.value("scene", ""))
    << "</code>"
    << (res.value("case", "").empty() ? "" : ", case <code>" + esc(res["case"]) + "</code>")
    << "</p>\n";
  for (const json& w : res.value("warnings", json::array()))
    h << "<p><b>warning:</b> " << esc(w.get<std::string>()) << "</p>\n";
}

void report_result(std::ostringstream& h, const json& res) {
  h << "<h2>Input and result</h2>\n"
    << img("views/initial.png", "rest pose as dropped", 384)
    << img("views/final.png", "solved pose", 384) << "\n";
  const json& m = res["metrics"];
  h << "<p>non-collision " << num(m, "non_collision") << ", contact " << num(m, "contact")
    << "; final losses: L_BC " << num(res["losses"], "bc") << " px&sup2;, L_RP "
    << num(res["losses"], "rp") << ", L_SDF " << num(res["losses"], "sdf") << "</p>\n";
  const json& cc = res["clip_choice"];
  if (cc.is_object() && cc.contains("clip"))
    h << "<p>clip proposal: <b>" << esc(cc.value("clip", "")) << "</b> &mdash; "
      << esc(cc.value("clip_reason", "")) << "; " << esc(cc.value("reason", "")) << "</p>\n";
}

void report_stage1(std::ostringstream& h, const json& s, const json& secs) {
  h << "<h2>Stage 1: single view</h2>\n<p>view " << s["view"].value("index", -1) << " (azimuth "
    << num(s["view"], "azimuth_deg", "%.0f") << ", elevation "
    << num(s["view"], "elevation_deg", "%.0f") << ", occlusion "
    << num(s["view"], "occlusion", "%.3f") << "), " << num(secs, "stage1", "%.2f") << " s</p>\n"
    << img("views/stage1_render.png", "render") << img("views/stage1_mask.png", "dilated mask");
  for (const json& p : s.value("proposals", json::array()))
    h << img(p.value("image", ""), "seed " + std::to_string(p.value("seed", 0ull)) +
                                       (p.value("valid", false) ? " accepted" : " rejected"));
  h << "<br>"
    << img("views/stage1_overlay.png", "bone correspondences: render (left), proposal (right)", 512)
    << "\n";
}

void report_stage2_round(std::ostringstream& h, const json& s, const json& secs) {
  const std::string name = s.value("name", "");
  h << "<h2>Stage 2, round " << s.value("round", 0) << "</h2>\n<p>gamma " << num(s, "gamma", "%.2f")
    << ", epsilon " << num(s, "epsilon", "%.0f") << " px&sup2;, status "
    << esc(s.value("status", ""))
    << (s.contains("note") ? " (" + esc(s.value("note", "")) + ")" : std::string()) << ", "
    << num(secs, name.c_str(), "%.2f")
    << " s</p>\n<table><tr><th>view</th><th>render</th><th>proposal</th>"
    << "<th>correspondences</th><th>L_BC</th><th>kept</th></tr>\n";
  const json attempts = s.value("attempts", json::array());
  const json per = attempts.empty() ? json::array() : attempts.back().value("views", json::array());
  const std::string tag = "views/stage2_r" + std::to_string(s.value("round", 0)) + "_v";
  for (std::size_t k = 0; k < s.value("views", json::array()).size(); ++k) {
    const json info = k < per.size() ? per[k] : json::object();
    const std::string base = tag + std::to_string(k);
    h << "<tr><td>" << k << "</td><td>" << img(base + "_render.png", "", 160) << "</td><td>"
      << img(base + "_proposal.png", "", 160) << "</td><td>"
      << (info.contains("loss") ? img(base + "_overlay.png", "", 320) : std::string("no matches"))
      << "</td><td>" << num(info, "loss", "%.1f") << "</td><td>"
      << (info.value("kept", false) ? "yes" : "no") << "</td></tr>\n";
  }
  h << "</table>\n";
}

void report_rotations(std::ostringstream& h, const json& res) {
  h << "<h2>Bone rotations</h2>\n<table><tr><th>bone</th><th>angle "
       "(deg)</th><th>axis-angle</th></tr>\n";
  for (const auto& [bone, a] : res["A"].items()) {
    const Vec3 v(a[0].get<double>(), a[1].get<double>(), a[2].get<double>());
    h << "<tr><td>" << esc(bone) << "</td><td>"
      << format("%.1f</td><td>%.3f %.3f %.3f", v.norm() * 180 / std::numbers::pi, v.x(), v.y(),
                v.z())
      << "</td></tr>\n";
  }
  h << "</table>\n";
}

void report_run(std::ostringstream& h, const json& res, const json& secs) {
  h << "<h2>Run</h2>\n<table>";
  for (const auto& [k, v] : secs.items()) {
    h << "<tr><td>" << esc(k) << "</td><td>" << format("%.3f s", v.get<double>()) << "</td></tr>";
  }
  h << "</table>\n<p>backends: <code>" << esc(res["backends"].dump()) << "</code></p>\n"
    << "<p>placement: <code>" << esc(res["placement"].dump()) << "</code></p>\n"
    << "<p>files: <a href=\"posed.glb\">posed.glb</a>, <a "
       "href=\"initial.glb\">initial.glb</a>, <a href=\"result.json\">result.json</a></p>\n";
}

}  // namespace

std::string report_html(const json& res, const json& timings) {
  const json& secs = timings.contains("seconds") ? timings["seconds"] : json::object();
  std::ostringstream h;
  report_head(h, res);
  report_result(h, res);
  for (const json& s : res["stages"]) {
    if (s.value("name", "") == "stage1")
      report_stage1(h, s, secs);
    else
      report_stage2_round(h, s, secs);
  }
  const json viewer = res.value("viewer", json::object());
  h << report_viewer_html(viewer.contains("unavailable") ? esc(viewer.value("unavailable", ""))
                                                         : std::string());
  // No fit log (nothing was fitted in this run), no plot.
  if (const std::string plot = res.value("convergence_plot", ""); !plot.empty())
    h << "<h2>Convergence</h2>\n"
      << img(plot, "loss terms and bone rotation angles against the step", 900) << "\n";
  report_rotations(h, res);
  report_run(h, res, secs);
  h << "</body></html>\n";
  return h.str();
}

}  // namespace a3syn
