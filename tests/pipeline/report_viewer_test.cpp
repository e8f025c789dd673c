// The report's 3D viewer in a real browser (issue 11 item 8): headless Chromium opens
// report.html from disk, the test waits for the models to load and compares the viewer's
// object mask (the page's #mask mode) with a3syn's own render from the same camera, for the
// solved pose and, after the toggle, the initial one; any console error fails it.
#include <gtest/gtest.h>
#include <sys/wait.h>

#include <cstdlib>
#include <filesystem>
#include <string>

#include "a3syn/core/file_io.h"
#include "a3syn/core/png_io.h"
#include "a3syn/examples/example_quadruped.h"
#include "a3syn/examples/example_scene.h"
#include "a3syn/optim/articulation.h"
#include "a3syn/optim/fit_pose.h"
#include "a3syn/pipeline/outputs.h"
#include "a3syn/pipeline/placement.h"
#include "a3syn/render/layers.h"
#include "a3syn/rig/posed_mesh.h"
#include "support/test_paths.h"

using namespace a3syn;
namespace fs = std::filesystem;

namespace {

const fs::path kViewerTools = a3syn::test::source_dir() / "tools" / "viewer";

//! Why the browser test cannot run here, or empty.
std::string missing_browser() {
  if (std::system("command -v node >/dev/null 2>&1") != 0) return "node is not installed";
  const char* chromium = std::getenv("CHROMIUM");
  if (!fs::exists(chromium ? chromium : "/usr/bin/chromium"))
    return "chromium is not installed (scripts/setup.sh installs Debian's)";
  for (const char* m : {"three", "puppeteer-core"})
    if (!fs::exists(kViewerTools / "node_modules" / m))
      return std::string("tools/viewer/node_modules/") + m + " is missing (scripts/setup.sh)";
  return {};
}

//! Runs tools/viewer/screenshot.js: mask_solved.png, mask_initial.png, lit.png into dir.
int screenshots(const fs::path& report, const fs::path& dir, std::string& log) {
  const fs::path log_file = dir / "browser.log";
  const std::string cmd = "node '" + (kViewerTools / "screenshot.js").string() + "' '" +
                          report.string() + "' '" + dir.string() + "' >'" + log_file.string() +
                          "' 2>&1";
  const int status = std::system(cmd.c_str());
  log = read_file_text(log_file);
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

double iou(const Image& shot, const Image& mask) {
  EXPECT_EQ(shot.width, mask.width);
  EXPECT_EQ(shot.height, mask.height);
  if (shot.width != mask.width || shot.height != mask.height) return 0;
  long both = 0, either = 0;
  for (int y = 0; y < mask.height; ++y)
    for (int x = 0; x < mask.width; ++x) {
      const bool a = shot.at(x, y, 0) > 127, b = mask.at(x, y) > 127;
      both += a && b;
      either += a || b;
    }
  return either ? static_cast<double>(both) / either : 0;
}

}  // namespace

TEST(ReportViewer, ChromiumShowsBothPosesWhereA3synRendersThem) {
  const std::string why = missing_browser();
  if (!why.empty()) GTEST_SKIP() << "browser test skipped: " << why;

  const RiggedAsset rig = make_example_quadruped();
  const TriangleMesh meadow = make_example_scene("meadow");
  PipelineOptions o;
  o.image_size = 256;
  o.sdf.resolution = 32;
  PlacementOptions place;
  place.yaw_deg = 30;
  const PreparedScene job =
      prepare_scene(rig, meadow, place_object(posed_mesh(rig, rest_state(rig)).vertices, place), o);
  // A pose far from rest so the toggle's two masks differ clearly.
  const Articulation model(rig, rest_state(rig));
  PipelineResult r;
  r.parameters = rest_parameters(model, job.placement);
  for (std::size_t b = 0; b < r.parameters.A.size(); ++b)
    r.parameters.A[b] = Vec3(0.35 * std::sin(1.0 + b), 0.2 * std::cos(2.0 * b), 0.45);
  r.parameters.T.translation += Vec3(0.1, 0.05, 0);
  r.pose = to_pose(model, r.parameters);  // what write_outputs writes

  const fs::path dir = fs::temp_directory_path() / ("a3syn_viewer_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir);
  ReportOptions report;
  report.three_dir = kViewerTools / "node_modules" / "three";
  write_outputs(dir, r, job, JobDescription{}, o, report);
  ASSERT_TRUE(fs::exists(dir / "viewer" / "models.js"));
  ASSERT_TRUE(fs::exists(dir / "initial.glb"));
  ASSERT_NE(read_file_text(dir / "report.html").find("viewer/a3syn_viewer.js"), std::string::npos);

  const TriangleMesh solved = posed_mesh(rig, rest_state(rig), r.pose);
  const Camera cam = report_camera(job.rest, solved, nlohmann::json::object(), o.image_size);
  LayerOptions lo;
  lo.rgb = false;
  lo.vertex_visibility = false;
  const Image solved_mask = render_layers(solved, nullptr, cam, lo).object_mask;
  const Image rest_mask = render_layers(job.rest, nullptr, cam, lo).object_mask;

  std::string log;
  ASSERT_EQ(screenshots(dir / "report.html", dir, log), 0) << log;
  const Image solved_shot = read_png(dir / "mask_solved.png");
  const Image initial_shot = read_png(dir / "mask_initial.png");
  const double solved_iou = iou(solved_shot, solved_mask),
               initial_iou = iou(initial_shot, rest_mask);
  const double crossed = iou(initial_shot, solved_mask);
  std::printf("IoU viewer/a3syn: solved %.4f, initial %.4f; initial shot vs solved mask %.4f\n",
              solved_iou, initial_iou, crossed);
  EXPECT_GE(solved_iou, 0.9);
  EXPECT_GE(initial_iou, 0.9);
  EXPECT_LT(crossed, initial_iou - 0.1) << "the toggle did not change the pose";

  // The page as a person sees it (lit, with the scene) is not one flat colour.
  const Image lit = read_png(dir / "lit.png");
  int differing = 0;
  for (int y = 0; y < lit.height; ++y)
    for (int x = 0; x < lit.width; ++x) differing += lit.at(x, y, 1) != lit.at(0, 0, 1);
  EXPECT_GT(differing, 1000) << "the lit view is one flat colour";
  fs::remove_all(dir);
}
