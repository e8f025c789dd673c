#pragma once
// What a run leaves in its output directory (issue 10 item 4): posed.glb (the input asset on
// the solved pose, rig intact, the scene beside it), initial.glb (the object as dropped),
// result.json, views/ (written by the stages, plus the initial and final pose here),
// convergence.png and report.html, one static page that shows it all in the paper's order
// with images by relative path, and a 3D viewer of both poses (report_viewer.h) in viewer/.
#include <filesystem>
#include <map>
#include <string>

#include "a3syn/pipeline/pipeline.h"

namespace a3syn {

//! What the run was asked to do, for result.json and the report.
struct JobDescription {
  std::string object;  //!< paths as given
  std::string scene;
  std::string prompt;
  std::string case_id;       //!< empty unless from a cases file
  nlohmann::json placement;  //!< how the object was dropped (location, size, yaw or the case's)
  nlohmann::json backends;   //!< proposals, correspondence, verifier and their settings
  nlohmann::json options;    //!< options_json
  std::vector<std::string> warnings;
  std::map<std::string, double> seconds;  //!< extra wall times (load, sdf, ...): timings.json
};

//! Where the report's viewer gets three.js (a directory holding build/three.min.js and
//! examples/js/, the npm package); empty: the report says it has no 3D viewer.
struct ReportOptions {
  std::filesystem::path three_dir;
};

//! The camera of views/initial.png and views/final.png (and the 3D viewer's first view):
//! the stage-1 view's direction (`view`'s azimuth_deg / elevation_deg, else 30 / 25) framing
//! both poses; `target` receives the centre it looks at.
Camera report_camera(const TriangleMesh& rest, const TriangleMesh& solved,
                     const nlohmann::json& view, int size, Vec3* target = nullptr);

//! result.json's content (docs/result_format.md): everything about the run except wall
//! times, so the same inputs and backend answers give the same bytes.
nlohmann::json result_json(const PipelineResult& result, const PreparedScene& job,
                           const JobDescription& description);

//! timings.json's content: {"format": "a3syn-timings/1", "seconds": {name: wall seconds}},
//! description.seconds (load, sdf, outputs, ...) and result.seconds (per stage).
nlohmann::json timings_json(const PipelineResult& result, const JobDescription& description);

//! Writes posed.glb, initial.glb, result.json, timings.json, views/initial.png,
//! views/final.png, convergence.png, report.html and viewer/ into dir (the run's work folder).
void write_outputs(const std::filesystem::path& dir, const PipelineResult& result,
                   const PreparedScene& job, const JobDescription& description,
                   const PipelineOptions& options, const ReportOptions& report = {});

//! The report page for a result.json and its timings.json (image paths relative to the page).
std::string report_html(const nlohmann::json& result, const nlohmann::json& timings);

}  // namespace a3syn
