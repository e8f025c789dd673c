// a3syn sdf SCENE [--resolution N | --voxel SIZE] [--around x,y,z --radius R] [-o GRID]
//                 [--query POINTS.json -o OUT.json] [--slice-png FILE --axis y --at VALUE]
// SCENE may also be a grid written by -o (.sdf), so queries and slices reuse it.
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <nlohmann/json.hpp>

#include "a3syn/core/errors.h"
#include "a3syn/core/file_io.h"
#include "a3syn/core/format.h"
#include "a3syn/core/json_values.h"
#include "a3syn/core/output_batch.h"
#include "a3syn/scene/scene_mesh.h"
#include "a3syn/scene/scene_sdf.h"
#include "a3syn/scene/sdf_io.h"
#include "a3syn/scene/slice_png.h"
#include "cli_util.h"
#include "commands.h"
#include "terminal_progress.h"

namespace a3syn::cli {

namespace {

struct SdfArgs {
  std::string scene;
  int resolution = 128;
  double voxel = 0;
  std::vector<double> around;
  double radius = 1.0;
  std::string output;
  std::string query;
  std::string slice_png;
  std::string axis = "y";
  double at = 0;
  bool at_given = false;
};

std::vector<Vec3> read_query_points(const std::filesystem::path& path) {
  const nlohmann::json j = read_json_file(path);
  if (!j.is_object() || !j.contains("points") || !j["points"].is_array())
    throw InvalidInput(path.string() + ": expected {\"points\": [[x, y, z], ...]}");
  std::vector<Vec3> points;
  for (std::size_t i = 0; i < j["points"].size(); ++i) {
    points.push_back(
        json_vec3(j["points"][i], path.string() + ": points[" + std::to_string(i) + "]"));
  }
  return points;
}

//! The slice coordinate: --at, else the grid's middle; InvalidInput outside the grid.
double slice_at(const SdfArgs& a, const SdfGrid& g, int axis) {
  const double lo = g.origin[axis], hi = g.max_corner()[axis];
  const double at = a.at_given ? a.at : 0.5 * (lo + hi);
  if (at < lo || at > hi) {
    throw InvalidInput(format("--at %.6g is outside the grid, whose %s runs from %.6g to %.6g", at,
                              a.axis.c_str(), lo, hi));
  }
  return at;
}

void run_sdf(const SdfArgs& a) {
  const CommonFlags& flags = common_flags();
  const std::filesystem::path scene = a.scene;
  if (!a.query.empty() && a.output.empty())
    throw InvalidInput("sdf: --query needs -o OUT.json for the sampled values");
  // Every output before the (possibly long) build: writable, not a directory, its format's
  // extension (a grid is .sdf, sampled values .json), none the same file as an input.
  check_outputs({{"-o", a.output, {a.query.empty() ? ".sdf" : ".json"}},
                 {"--slice-png", a.slice_png, {".png"}}},
                {a.scene, a.query});
  // Check every input before the (possibly long) build, so bad input writes nothing.
  std::vector<Vec3> queries;
  if (!a.query.empty()) queries = read_query_points(a.query);
  int axis = -1;
  if (!a.slice_png.empty()) {
    if (a.axis == "x")
      axis = 0;
    else if (a.axis == "y")
      axis = 1;
    else if (a.axis == "z")
      axis = 2;
    else
      throw InvalidInput("sdf: --axis must be x, y or z, got '" + a.axis + "'");
  }
  SdfOptions options;
  options.resolution = a.resolution;
  options.voxel = a.voxel;
  if (!a.around.empty()) {
    if (a.around.size() != 3) throw InvalidInput("sdf: --around takes x,y,z");
    options.around = Vec3(a.around[0], a.around[1], a.around[2]);
    options.radius = a.radius;
  }
  SceneSdf sdf;
  if (is_scene_sdf_file(scene)) {
    sdf = load_scene_sdf(scene);
    if (axis >= 0) slice_at(a, sdf.grid(), axis);
  } else {
    std::vector<std::string> warnings;
    // Distances need geometry only; skipping texture decoding halves the load of textured scenes.
    LoadOptions geometry_only;
    geometry_only.decode_textures = false;
    const TriangleMesh mesh = load_scene_mesh(scene, &warnings, geometry_only);
    if (!flags.quiet)
      for (const std::string& w : warnings) std::fprintf(stderr, "a3syn: warning: %s\n", w.c_str());
    const auto t0 = std::chrono::steady_clock::now();
    sdf = build_scene_sdf(mesh, options, terminal_progress(flags.quiet));
    detail("sdf: " + std::to_string(sdf.grid().point_count()) + " grid points in " +
           std::to_string(
               std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count()) +
           " s");
    if (axis >= 0) slice_at(a, sdf.grid(), axis);  // before anything is written
    if (!flags.quiet) {
      const SdfGrid& g = sdf.grid();
      std::printf("sdf %d x %d x %d, voxel %.6g, origin %.6g %.6g %.6g, %zu triangles\n", g.dims[0],
                  g.dims[1], g.dims[2], g.voxel, g.origin[0], g.origin[1], g.origin[2],
                  mesh.triangle_count());
    }
    if (!a.output.empty() && a.query.empty()) {
      save_scene_sdf(a.output, sdf, scene.string());
      if (!flags.quiet) std::printf("wrote %s\n", a.output.c_str());
    }
  }
  if (!a.query.empty()) {
    nlohmann::json values = nlohmann::json::array(), gradients = nlohmann::json::array();
    for (const Vec3& p : queries) {
      Vec3 g;
      values.push_back(sdf.sample(p, g));
      gradients.push_back({g[0], g[1], g[2]});
    }
    write_json_file(a.output, {{"sdf", values}, {"gradient", gradients}});
    if (!flags.quiet) std::printf("wrote %s (%zu points)\n", a.output.c_str(), queries.size());
  }
  if (!a.slice_png.empty()) {
    const SdfGrid& g = sdf.grid();
    const double at = slice_at(a, g, axis);
    write_slice_png(a.slice_png, sdf_slice_image(sdf, axis, at));
    if (!flags.quiet)
      std::printf("wrote %s (%s = %.6g)\n", a.slice_png.c_str(), a.axis.c_str(), at);
  }
}

}  // namespace

void register_sdf(CLI::App& app) {
  auto args = std::make_shared<SdfArgs>();
  CLI::App* cmd = app.add_subcommand(
      "sdf", "signed distance field of a scene (negative inside; sign from the winding number)");
  cmd->add_option("scene", args->scene, "scene file (.glb/.gltf/.obj/.ply/.fbx) or a saved grid")
      ->required();
  cmd->add_option("--resolution", args->resolution, "samples along the longest side")
      ->capture_default_str();
  cmd->add_option("--voxel", args->voxel, "voxel size in scene units (instead of --resolution)")
      ->check(finite_in(1e-9, 1e9));
  cmd->add_option("--around", args->around, "grid around this point: x,y,z")
      ->check(finite_in(-1e9, 1e9))
      ->delimiter(',')
      ->expected(3);
  cmd->add_option("--radius", args->radius, "half-size of the grid around --around")
      ->check(finite_in(1e-9, 1e9))
      ->capture_default_str();
  cmd->add_option("-o,--output", args->output,
                  "grid file to write (.sdf), or OUT.json with --query");
  cmd->add_option("--query", args->query, "POINTS.json {\"points\": [[x,y,z],...]} to sample");
  cmd->add_option("--slice-png", args->slice_png, "write a PNG of one slice");
  cmd->add_option("--axis", args->axis, "slice axis: x, y or z")->capture_default_str();
  cmd->add_option("--at", args->at, "slice coordinate (default: the grid's middle)")
      ->check(finite_in(-1e9, 1e9))
      ->each([args](const std::string&) { args->at_given = true; });
  // The grid (or query JSON) and the slice PNG, all or none.
  cmd->callback([args]() {
    OutputBatch outputs;
    run_sdf(*args);
    outputs.commit();
  });
}

}  // namespace a3syn::cli
