// a3syn render: one view (RGB, masks, depth, vertex visibility) or the camera ring (contact
// sheet + visibility per camera) of an object, alone or placed in a scene.
#include <cmath>
#include <cstdio>
#include <memory>
#include <nlohmann/json.hpp>
#include <sstream>

#include "a3syn/core/errors.h"
#include "a3syn/core/file_io.h"
#include "a3syn/core/format.h"
#include "a3syn/core/output_batch.h"
#include "a3syn/core/parallel.h"
#include "a3syn/core/png_io.h"
#include "a3syn/render/camera_ring.h"
#include "a3syn/render/grid.h"
#include "a3syn/render/layers.h"
#include "a3syn/render/mask.h"
#include "a3syn/render/ring_choice.h"
#include "a3syn/render/ring_sheet.h"
#include "a3syn/render/view_selection.h"
#include "cli_util.h"
#include "commands.h"
#include "placement_flags.h"
#include "render_inputs.h"

namespace a3syn::cli {
namespace {

struct RenderArgs {
  std::string object, scene, clip, cases, root, id, result;
  PlacementFlags place;
  double time = 0;
  std::string case_pose;  //!< "initial" or "target"
  bool ring = false;
  std::string view = "30,25";
  int size = 512;
  std::string out;
  double fov = 40, margin = 1.15;
  int supersample = 2;
  std::string mask, object_mask, dilated_mask, depth, vertex_json, json_out;
  double dilate = 0.15;
  int thumb = 128;
  std::uint64_t seed = 0;
  std::string background = "255,255,255";
};

// The ring's JSON: --json-out, else OUT with .json (empty for a single view).
std::filesystem::path ring_json_path(const RenderArgs& a) {
  if (!a.json_out.empty()) return a.json_out;
  return a.ring ? std::filesystem::path(a.out).replace_extension(".json") : std::filesystem::path();
}

// Numbers, then output names: bad input is refused before any file is read.
void check_flags(const RenderArgs& a, std::vector<double>& view, std::vector<double>& bg) {
  // 8192 px is 4x the paper's largest images; beyond it one view needs gigabytes.
  if (a.size <= 0 || a.size > 8192)
    throw InvalidInput("--image-size must be 1 to 8192 pixels, got " + std::to_string(a.size));
  if (a.thumb <= 0) throw InvalidInput("--thumb must be positive, got " + std::to_string(a.thumb));
  view = parse_numbers(a.view, 2, "--view");
  if (std::abs(view[1]) > 90)
    throw InvalidInput("--view '" + a.view + "': elevation must be within -90..90 degrees");
  bg = parse_numbers(a.background, 3, "--background");
  for (double v : bg)
    if (v < 0 || v > 255) throw InvalidInput("--background values must be 0..255");
  // Every output before any file is read: writable, not a directory, its format's extension,
  // none the same file as another or as an input.
  check_outputs({{"-o", a.out, {".png"}},
                 {"--mask", a.mask, {".png"}},
                 {"--object-mask", a.object_mask, {".png"}},
                 {"--dilated-mask", a.dilated_mask, {".png"}},
                 {"--depth", a.depth, {".png"}},
                 {"--vertex-visibility", a.vertex_json, {".json"}},
                 {"--json-out", ring_json_path(a), {".json"}}},
                {a.object, a.scene, a.cases, a.result});
}

// The object, the scene and how the object is posed and placed: a case's, overridden by the
// flags given.
ObjectPlacement render_placement(const RenderArgs& a, std::filesystem::path& object_path,
                                 std::filesystem::path& scene_path) {
  object_path = a.object;
  scene_path = a.scene;
  ObjectPlacement placement;
  if (!a.cases.empty()) {
    if (a.id.empty()) throw InvalidInput("--case needs --id");
    if (a.root.empty())
      throw InvalidInput("--case needs --root (the folder its paths are relative to)");
    if (a.case_pose.empty())
      throw InvalidInput("--case needs --case-pose initial (the rest-pose drop) or target");
    const CaseInputs c = read_case(a.cases, a.root, a.id, a.case_pose == "target");
    if (object_path.empty()) object_path = c.object;
    if (scene_path.empty()) scene_path = c.scene;
    placement = c.placement;
  } else if (object_path.empty()) {
    throw InvalidInput("render needs --object ASSET or --case CASES.json --id ID");
  }
  if (!a.clip.empty()) {
    placement.clip = a.clip;
    placement.time = a.time;
  }
  placement.result = a.result;
  if (a.place.given()) {
    PlacementOptions po;
    po.location = placement_location(a.place).value_or(placement.placement.translation);
    po.size = a.place.size;
    po.yaw_deg = a.place.yaw.value_or(0.0);
    placement.drop = po;
  }
  return placement;
}

// What the ring's JSON says: the framing, the sheet, the chosen views and every view's
// visibility.
nlohmann::json ring_json(const RenderArgs& a, const RingChoice& choice, const RingOptions& ring,
                         const BoundingSphere& sphere) {
  nlohmann::json jv = nlohmann::json::array();
  for (std::size_t i = 0; i < choice.views.size(); ++i) {
    const RingView& v = choice.views[i];
    const ViewStats& st = choice.stats[i];
    jv.push_back({{"index", i},
                  {"azimuth_deg", v.azimuth_deg},
                  {"elevation_deg", v.elevation_deg},
                  {"object_pixels", st.object_pixels},
                  {"visible_pixels", st.visible_pixels},
                  {"visibility", st.visibility},
                  {"occlusion", st.occlusion}});
  }
  return {{"size", a.size},
          {"fov_y_deg", a.fov},
          {"distance", fitting_distance(sphere, ring)},
          {"center", {sphere.center.x(), sphere.center.y(), sphere.center.z()}},
          {"radius", sphere.radius},
          {"sheet",
           {{"file", std::filesystem::path(a.out).filename().string()},
            {"columns", ring.azimuths},
            {"thumb", a.thumb},
            {"order", "row = elevation, column = azimuth"}}},
          {"stage1_view", choice.stage1},
          {"stage2_views", choice.stage2},
          {"seed", a.seed},
          {"views", jv}};
}

void render_ring(const RenderArgs& a, const TriangleMesh& object, const TriangleMesh* scene,
                 const RingOptions& ring, const LayerOptions& layer, const BoundingSphere& sphere) {
  const RingChoice choice = choose_ring_views(object, scene, ring, {}, 4, a.seed);
  const std::vector<RingView>& views = choice.views;
  const std::vector<ViewStats>& stats = choice.stats;
  // Thumbnails rendered at their own size (supersampled), not shrunk from full renders.
  std::vector<Image> thumbs(views.size());
  std::vector<const TriangleMesh*> meshes{&object};
  if (scene) meshes.push_back(scene);
  RingOptions small = ring;
  small.width = small.height = a.thumb;
  const std::vector<RingView> small_views = camera_ring(sphere, small);
  parallel_for(views.size(), [&](std::size_t b, std::size_t e) {
    for (std::size_t i = b; i < e; ++i)
      thumbs[i] = render_rgb(meshes, small_views[i].camera, layer.shade, a.supersample);
  });
  const int k0 = choice.stage1;
  write_png(a.out, ring_sheet(thumbs, views, ring.azimuths, k0, choice.stage2));
  const std::filesystem::path json_path = ring_json_path(a);
  write_json_file(json_path, ring_json(a, choice, ring, sphere));
  if (!common_flags().quiet)
    std::printf(
        "ring: %zu views, stage-1 view %d (azimuth %.0f, elevation %.0f, occlusion %.3f), sheet "
        "%s, json %s\n",
        views.size(), k0, views[k0].azimuth_deg, views[k0].elevation_deg, stats[k0].occlusion,
        a.out.c_str(), json_path.string().c_str());
}

// One view: the RGB image and whichever masks, depth and vertex visibility were asked for.
void render_one_view(const RenderArgs& a, const std::vector<double>& view,
                     const TriangleMesh& object, const TriangleMesh* scene, const RingOptions& ring,
                     LayerOptions layer, const BoundingSphere& sphere) {
  const Camera cam = orbit_camera(sphere, view[0], view[1], fitting_distance(sphere, ring), ring);
  const Vec3 eye = cam.position();
  detail(format("camera at %.4g %.4g %.4g looking at %.4g %.4g %.4g, fov %g deg, %dx%d px", eye.x(),
                eye.y(), eye.z(), sphere.center.x(), sphere.center.y(), sphere.center.z(), a.fov,
                cam.width, cam.height));
  layer.vertex_visibility = !a.vertex_json.empty();
  const ObjectLayers l = render_layers(object, scene, cam, layer);
  write_png(a.out, l.rgb);
  if (!a.mask.empty()) write_png(a.mask, l.visible_mask);
  if (!a.object_mask.empty()) write_png(a.object_mask, l.object_mask);
  if (!a.dilated_mask.empty())
    write_png(a.dilated_mask,
              dilate_mask(l.object_mask, default_dilation_radius(a.size, a.size, a.dilate)));
  if (!a.depth.empty()) write_png(a.depth, depth_preview(l.buffers));
  if (!a.vertex_json.empty()) {
    int seen = 0;
    for (std::uint8_t v : l.vertex_visible) seen += v;
    write_json_file(a.vertex_json, {{"visible", l.vertex_visible},
                                    {"visible_count", seen},
                                    {"count", l.vertex_visible.size()}});
  }
  if (!common_flags().quiet) {
    const double vis = l.object_pixels ? double(l.visible_pixels) / l.object_pixels : 0.0;
    std::printf(
        "view azimuth %g elevation %g: object pixels %d, visible %d, visibility %.4f, occlusion "
        "%.4f -> %s\n",
        view[0], view[1], l.object_pixels, l.visible_pixels, vis, 1 - vis, a.out.c_str());
  }
}

void run_render(const RenderArgs& a) {
  std::vector<double> view, bg;
  check_flags(a, view, bg);
  std::filesystem::path object_path, scene_path;
  const ObjectPlacement placement = render_placement(a, object_path, scene_path);
  const TriangleMesh object = posed_object_mesh(object_path, placement);
  std::unique_ptr<TriangleMesh> scene;
  if (!scene_path.empty()) {
    scene = std::make_unique<TriangleMesh>(load_scene(scene_path));
    warn_size_mismatch(object.vertices, scene->vertices);
  }

  LayerOptions layer;
  for (int k = 0; k < 3; ++k) layer.shade.background[k] = static_cast<std::uint8_t>(bg[k]);
  layer.supersample = a.supersample;
  RingOptions ring;
  ring.width = ring.height = a.size;
  ring.fov_y_deg = a.fov;
  ring.margin = a.margin;
  const BoundingSphere sphere = bounding_sphere(object.vertices);
  if (a.ring)
    render_ring(a, object, scene.get(), ring, layer, sphere);
  else
    render_one_view(a, view, object, scene.get(), ring, layer, sphere);
}

}  // namespace

void register_render(CLI::App& app) {
  auto args = std::make_shared<RenderArgs>();
  CLI::App* cmd = app.add_subcommand(
      "render", "render an object (optionally in a scene): one view or the camera ring");
  cmd->add_option("--object", args->object, "rigged object (glTF/GLB, FBX, ...)");
  cmd->add_option("--clip", args->clip,
                  "animation clip to pose the object with (default: rest pose)");
  cmd->add_option("--time", args->time, "clip time in seconds")->check(finite_in(0.0, 1e6));
  cmd->add_option("--scene", args->scene, "scene mesh file");
  cmd->add_option("--result", args->result,
                  "RESULT.json (a3syn fit) or result.json (a3syn pose): render the solved pose");
  add_placement_flags(*cmd, args->place,
                      "where the object stands (bottom centre; replaces the case's or result's)");
  cmd->add_option("--case", args->cases, "benchmark cases file (a3syn-cases/1)");
  cmd->add_option(
      "--root", args->root,
      "folder the case paths are relative to (the shared/ folder for shared/benchmark/cases.json)");
  cmd->add_option("--id", args->id, "case id");
  cmd->add_option("--case-pose", args->case_pose,
                  "initial: the case's rest-pose drop; target: its target pose and placement")
      ->check(CLI::IsMember({"initial", "target"}));
  auto* view = cmd->add_option("--view", args->view,
                               "azimuth,elevation in degrees (azimuth 0 = object's +Z side)")
                   ->capture_default_str();
  auto* ring = cmd->add_flag("--ring", args->ring,
                             "render the 5 x 20 camera ring: contact sheet + visibility JSON");
  view->excludes(ring);
  cmd->add_option("--image-size", args->size, "image side in pixels")->capture_default_str();
  cmd->add_option("-o,--output", args->out, "output PNG (RGB; the contact sheet with --ring)")
      ->required();
  cmd->add_option("--fov", args->fov, "vertical field of view, degrees")->capture_default_str();
  cmd->add_option("--margin", args->margin, "bounding sphere margin of the framing distance")
      ->capture_default_str();
  cmd->add_option("--supersample", args->supersample, "RGB supersampling factor (1-8)")
      ->capture_default_str();
  cmd->add_option("--background", args->background, "background colour R,G,B (sRGB 0-255)")
      ->capture_default_str();
  cmd->add_option("--mask", args->mask, "write the visible object mask (with the scene) PNG");
  cmd->add_option("--object-mask", args->object_mask,
                  "write the object mask (without the scene) PNG");
  cmd->add_option("--dilated-mask", args->dilated_mask,
                  "write the dilated object mask PNG (white = repaint)");
  cmd->add_option("--dilate", args->dilate, "dilation radius as a fraction of the image side")
      ->capture_default_str();
  cmd->add_option("--depth", args->depth, "write a depth preview PNG (near bright)");
  cmd->add_option("--vertex-visibility", args->vertex_json, "write per-vertex visibility JSON");
  cmd->add_option("--json-out", args->json_out, "ring JSON file (default: OUT with .json)");
  cmd->add_option("--thumb", args->thumb, "contact sheet cell size in pixels")
      ->capture_default_str();
  cmd->add_option("--seed", args->seed, "seed of the stage-2 view draw")->capture_default_str();
  // All outputs (image, masks, depth, JSON) or none: a bad --mask path leaves no -o image.
  cmd->callback([args] {
    OutputBatch outputs;
    run_render(*args);
    outputs.commit();
  });
}

}  // namespace a3syn::cli
