#pragma once
// The report's 3D look (issue 11 item 8): posed.glb in the scene in an interactive three.js
// viewer that works from the local file with no network. file:// pages can neither fetch()
// local files nor load ES modules in Chromium, so three.js goes beside the report as classic
// scripts (three r147, the last release with examples/js) and the GLBs are embedded as
// base64 in viewer/models.js. "#mask" after the page's address shows the object alone, unlit
// white on black: what the browser test compares with a3syn's own object mask.
#include <filesystem>
#include <string>

#include "a3syn/core/camera.h"

namespace a3syn {

struct ReportViewerFiles {
  std::filesystem::path posed_glb;    //!< the solved pose with the scene beside it
  std::filesystem::path initial_glb;  //!< the object as dropped (rest pose), no scene
  std::string scene_node = "scene";   //!< root node of posed_glb that is the scene
};

//! Writes viewer/ (three.js copied from three_dir, the viewer script, models.js) beside the
//! report in dir, opening on `camera` orbiting `target`. Returns an empty string when written,
//! else why there is no viewer (three_dir empty or without three.js); libraries never print.
std::string write_report_viewer(const std::filesystem::path& dir,
                                const std::filesystem::path& three_dir,
                                const ReportViewerFiles& files, const Camera& camera,
                                const Vec3& target);

//! The report's section: the viewer, the pose toggle, or `unavailable` (why there is none).
std::string report_viewer_html(const std::string& unavailable);

}  // namespace a3syn
