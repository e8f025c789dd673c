// a3syn fit --object ASSET [--scene SCENE | --floor Y] --initial PLACEMENT.json
//           --targets TARGETS.json -o RESULT.json [--plot FILE.png]
// Solves the bone rotations A and the similarity T so the object's bones land on the 2D
// targets (docs/targets_format.md), with the rotation penalty and the scene SDF loss.
#include <cstdio>
#include <filesystem>
#include <memory>
#include <nlohmann/json.hpp>
#include <optional>

#include "a3syn/core/bounding_box.h"
#include "a3syn/core/errors.h"
#include "a3syn/core/file_io.h"
#include "a3syn/core/format.h"
#include "a3syn/core/output_batch.h"
#include "a3syn/core/png_io.h"
#include "a3syn/optim/convergence_plot.h"
#include "a3syn/optim/fit_check.h"
#include "a3syn/optim/fit_pose.h"
#include "a3syn/optim/presets.h"
#include "a3syn/optim/targets_io.h"
#include "a3syn/pipeline/posed_glb.h"
#include "a3syn/rig/posed_mesh.h"
#include "a3syn/scene/scene_mesh.h"
#include "a3syn/scene/scene_sdf_field.h"
#include "a3syn/scene/sdf_io.h"
#include "cli_util.h"
#include "commands.h"
#include "dof_flags.h"
#include "load_object.h"
#include "placement_flags.h"
#include "terminal_progress.h"

namespace a3syn::cli {

namespace {

struct FitArgs {
  std::string object, scene, initial, targets, output, plot, posed;
  PlacementFlags place;
  double floor = 0.0;
  bool floor_given = false;
  int sdf_resolution = 128;
  int steps = -1;
  double lambda_rp = 100.0, lambda_bc = 1.0, lambda_pen = 1000.0, lambda_contact = 1000.0,
         alpha = 1.2;
  double lr = 1e-2, lr_scale = 1e-5;
  std::string preset{preset_name(default_preset)};
  // Unset: the preset's value.
  std::optional<double> epsilon, tau, keep_ratio;
  std::optional<int> filter_passes;
  bool no_view_filter = false;
  DegreesOfFreedomOptions dof;
};

//! The views' bone targets (corr/bone_correspondence.h); per view a summary into corr.
std::vector<FitView> correspondence_views(const Articulation& model,
                                          const std::vector<TargetView>& targets,
                                          const BoneCorrespondenceOptions& co,
                                          const std::string& where, nlohmann::json& corr) {
  std::vector<FitView> views;
  views.reserve(targets.size());
  for (std::size_t c = 0; c < targets.size(); ++c) {
    const BoneCorrespondence bc =
        bone_correspondence(model.vertex_bone(), model.bone_count(), targets[c].matches, co);
    if (bc.clusters.empty())
      throw InvalidInput(format(
          "%s: view %zu: no bone keeps a match after the filters (%d below tau, %d outliers, %d "
          "on no bone)",
          where.c_str(), c, bc.dropped_score, bc.dropped_outlier, bc.unassigned));
    if (!common_flags().quiet)
      std::printf(
          "view %zu: %d matches -> %zu bones (%d below tau, %d beyond one standard deviation, %d "
          "on no bone)\n",
          c, bc.matches, bc.clusters.size(), bc.dropped_score, bc.dropped_outlier, bc.unassigned);
    corr.push_back({{"matches", bc.matches},
                    {"bones", bc.clusters.size()},
                    {"dropped_score", bc.dropped_score},
                    {"dropped_outlier", bc.dropped_outlier},
                    {"unassigned", bc.unassigned}});
    views.push_back({targets[c].camera, bc.clusters});
  }
  return views;
}

//! --scene (a mesh or an .sdf grid, kept in storage) or --floor as the SDF field; null for
//! neither.
std::unique_ptr<SdfField> scene_field(const FitArgs& a, SceneSdf& storage,
                                      const TriangleMesh* mesh) {
  if (!a.scene.empty() && a.floor_given)
    throw InvalidInput("fit: give --scene or --floor, not both");
  if (!a.scene.empty()) {
    if (is_scene_sdf_file(a.scene)) {
      storage = load_scene_sdf(a.scene);
    } else {
      SdfOptions so;
      so.resolution = a.sdf_resolution;
      storage = build_scene_sdf(*mesh, so, terminal_progress(common_flags().quiet));
    }
    return std::make_unique<SceneSdfField>(storage);
  }
  if (a.floor_given) return std::make_unique<PlaneSdf>(Vec3::UnitY(), a.floor);
  return nullptr;
}

//! What to try for each way a fit fails, naming the flags.
std::string fit_problem_hint(FitProblem kind, const FitArgs& a) {
  switch (kind) {
    case FitProblem::targets_outside:
      return " (check the camera's width, height and focal length in --targets " + a.targets + ")";
    case FitProblem::scale_collapse:
      return " (lower --lr-scale, now " + std::to_string(a.lr_scale) + ")";
    case FitProblem::loss_above_noise:
      return " (try more --steps, a smaller --lambda-rp or --lr, or an --initial placement "
             "nearer the targets)";
  }
  return {};
}

// A scene mesh (not an .sdf grid) is kept for the size check and the posed GLB.
std::unique_ptr<TriangleMesh> fit_scene_mesh(const FitArgs& a, const std::vector<Vec3>& rest,
                                             const Similarity& T) {
  if (a.scene.empty() || is_scene_sdf_file(a.scene)) return nullptr;
  auto mesh = std::make_unique<TriangleMesh>(load_scene_mesh(a.scene));
  warn_size_mismatch(T.apply(rest), mesh->vertices);
  return mesh;
}

FitOptions fit_options(const FitArgs& a, std::size_t view_count) {
  FitOptions o;
  o.steps = a.steps >= 0 ? a.steps : (view_count > 1 ? 100 : 200);
  o.learning_rates.articulation = o.learning_rates.translation = o.learning_rates.rotation = a.lr;
  o.learning_rates.log_scale = a.lr_scale;
  o.loss.lambda_bc = a.lambda_bc;
  o.loss.lambda_rp = a.lambda_rp;
  o.loss.alpha = a.alpha;
  o.loss.sdf.lambda_penetration = a.lambda_pen;
  o.loss.sdf.lambda_contact = a.lambda_contact;
  return o;
}

// Stage 2's epsilon filter over the views' starting losses (a single view, stage 1, is never
// filtered), reported per view.
std::optional<ViewFilterResult> filter_fit_views(const FitArgs& a, std::size_t view_count,
                                                 const std::vector<double>& losses,
                                                 const ViewFilterOptions& vo) {
  std::optional<ViewFilterResult> filter;
  if (view_count > 1 && !a.no_view_filter) {
    filter = filter_views(losses, vo);
    if (filter->status == ViewFilterStatus::none_passed)
      throw SolverError(a.targets + ": " + filter->note +
                        "; to fit anyway raise --epsilon above the smallest view loss, set "
                        "--view-keep-ratio, or pass --no-view-filter (or start from an "
                        "--initial placement nearer the targets)");
  }
  if (!common_flags().quiet && view_count > 1) {
    for (std::size_t c = 0; c < losses.size(); ++c)
      std::printf("view %zu: L_BC %.3f at the start%s\n", c, losses[c],
                  !filter || filter->kept[c] ? "" : " >= epsilon, dropped");
    if (filter && !filter->note.empty()) std::printf("%s\n", filter->note.c_str());
  }
  return filter;
}

// Every tenth of the steps (every step with -v) and the last.
void print_steps(const FitResult& r, const Articulation& model, int steps) {
  const int every = common_flags().verbose > 0 ? 1 : std::max(1, steps / 10);
  for (const StepRecord& s : r.log)
    if (s.step % every == 0 || s.step == r.log.back().step) {
      const std::string extra =
          model.translated_count() > 0
              ? format("  tp %.6g  seam gap %.3f%%", s.terms.tp, 100 * s.terms.seam_gap)
              : "";
      std::printf("step %4d  total %.6g  bc %.6g  rp %.6g  sdf %.6g%s\n", s.step, s.terms.total,
                  s.terms.bc, s.terms.rp, s.terms.sdf, extra.c_str());
    }
}

// RESULT.json; `why` collects the check's problems with the flags to try.
nlohmann::json fit_result_json(const FitArgs& a, const FitResult& r, const Articulation& model,
                               const std::vector<double>& losses,
                               const std::optional<ViewFilterResult>& filter,
                               const nlohmann::json& corr, const FitCheck& check,
                               std::string& why) {
  nlohmann::json out = fit_result_to_json(r, model);
  out["views"] = view_filter_to_json(losses, filter ? &*filter : nullptr);
  if (filter && !filter->note.empty()) out["view_note"] = filter->note;
  out["object"] = a.object;
  out["correspondence"] = corr;
  out["check"] = {{"error_px", check.error_px}, {"noise_px", check.noise_px}};
  for (const FitCheck::Problem& p : check.problems) {
    out["problems"].push_back(p.message);
    why += (why.empty() ? "" : "; ") + p.message + fit_problem_hint(p.kind, a);
  }
  if (check.failed() && !r.diverged) out["status"] = "failed";
  return out;
}

// --plot and --posed.
void write_fit_extras(const FitArgs& a, const RiggedAsset& asset, const Articulation& model,
                      const FitResult& r, std::size_t used_views, const TriangleMesh* scene_mesh) {
  if (!a.plot.empty() && !r.log.empty()) {
    PlotOptions po;
    po.title = "a3syn fit: " + std::filesystem::path(a.object).filename().string() + ", " +
               std::to_string(used_views) + " view(s), " + std::to_string(r.steps_done) + " steps";
    po.bone_names = model.bone_name();
    write_png(a.plot, plot_bone_angles(r.log, po));
  }
  if (!a.posed.empty()) {
    PosedGlbOptions po;
    po.scene = scene_mesh;
    if (scene_mesh) po.scene_name = std::filesystem::path(a.scene).stem().string();
    write_posed_glb(asset, rest_state(asset), to_pose(model, r.parameters), a.posed, po);
  }
}

void run_fit(const FitArgs& a) {
  check_outputs({{"-o", a.output, {".json"}},
                 {"--plot", a.plot, {".png"}},
                 {"--posed", a.posed, {".glb", ".gltf"}}},
                {a.object == "example" ? "" : a.object, a.initial, a.targets, a.scene});
  // RESULT.json, the plot and the GLB: all or none.
  OutputBatch outputs;
  const RiggedAsset asset = load_object(a.object);
  if (asset.skins.empty())
    throw UnusableRig(a.object + ": the asset has no skin, nothing to articulate");
  const Articulation model(asset, rest_state(asset), degrees_of_freedom(asset, a.dof));
  FitParameters initial = parse_placement(read_json_file(a.initial), model, a.initial);
  const std::vector<Vec3> rest = posed_mesh(asset, rest_state(asset)).vertices;
  if (a.place.given()) {
    // The flags replace the file's similarity (its bone rotations stay); without --at the
    // object keeps the file's bottom centre.
    BoundingBox b;
    for (const Vec3& v : rest) b.extend(initial.T.apply(v));
    initial.T = placement_from_flags(a.place, rest, Vec3(b.center().x(), b.lo.y(), b.center().z()));
  }
  const std::unique_ptr<TriangleMesh> scene_mesh = fit_scene_mesh(a, rest, initial.T);
  const std::vector<TargetView> targets =
      parse_targets(read_json_file(a.targets), model, a.targets);

  const Preset preset = preset_from_name(a.preset);
  BoneCorrespondenceOptions co = correspondence_options(preset);
  if (a.tau) co.tau = *a.tau;
  if (a.filter_passes) co.filter_passes = *a.filter_passes;
  ViewFilterOptions vo = view_filter_options(preset);
  if (a.epsilon) vo.epsilon = *a.epsilon;
  if (a.keep_ratio) vo.keep_ratio = *a.keep_ratio;
  nlohmann::json corr = nlohmann::json::array();
  const std::vector<FitView> views = correspondence_views(model, targets, co, a.targets, corr);
  SceneSdf scene_sdf;
  const std::unique_ptr<SdfField> field = scene_field(a, scene_sdf, scene_mesh.get());

  const FitOptions o = fit_options(a, views.size());
  const std::vector<double> losses = view_losses(model, views, initial, o.loss);
  const std::optional<ViewFilterResult> filter = filter_fit_views(a, views.size(), losses, vo);
  // Joint limits: the asset model carries none yet, so FitOptions::max_bone_angle stays empty.
  const std::vector<FitView> used = filter ? kept_views(views, filter->kept) : views;
  std::vector<TargetView> used_targets;
  for (std::size_t c = 0; c < targets.size(); ++c)
    if (!filter || filter->kept[c]) used_targets.push_back(targets[c]);
  const FitResult r = fit(model, used, field.get(), initial, o);
  const FitCheck check = check_fit(model, used, used_targets, initial, r);

  if (!common_flags().quiet) print_steps(r, model, o.steps);
  std::string why;
  write_json_file(a.output, fit_result_json(a, r, model, losses, filter, corr, check, why));
  write_fit_extras(a, asset, model, r, used.size(), scene_mesh.get());
  // A fit that diverged or failed its check still leaves its outputs: they say why.
  outputs.commit();
  if (r.diverged) throw SolverError(r.message + " (written to " + a.output + ")");
  if (check.failed()) throw SolverError("fit failed: " + why + " (written to " + a.output + ")");
  if (!common_flags().quiet) std::printf("wrote %s\n", a.output.c_str());
}

}  // namespace

void register_fit(CLI::App& app) {
  auto a = std::make_shared<FitArgs>();
  CLI::App* cmd = app.add_subcommand("fit",
                                     "solve bone rotations A and similarity T so the bones land on "
                                     "2D targets (docs/targets_format.md)");
  cmd->add_option("--object", a->object,
                  "rigged asset (.glb/.gltf/.fbx/...) or \"example\" (built-in quadruped)")
      ->required();
  cmd->add_option("--scene", a->scene, "scene mesh or .sdf grid for the SDF loss (optional)");
  cmd->add_option("--floor", a->floor,
                  "instead of a scene: a floor plane y = FLOOR for the SDF loss")
      ->check(finite_in(-1e9, 1e9))
      ->each([a](const std::string&) { a->floor_given = true; });
  cmd->add_option("--sdf-resolution", a->sdf_resolution,
                  "SDF grid samples along the scene's longest side")
      ->capture_default_str();
  cmd->add_option("--initial", a->initial,
                  "PLACEMENT.json: initial similarity (and bone rotations), or a RESULT.json")
      ->required();
  add_placement_flags(*cmd, a->place, "where the object stands (replaces --initial's placement)");
  cmd->add_option("--targets", a->targets,
                  "TARGETS.json: per view a camera and target pixels per vertex")
      ->required();
  cmd->add_option("-o,--output", a->output, "RESULT.json")->required();
  cmd->add_option("--plot", a->plot, "PNG of each bone's angle against the step");
  cmd->add_option("--posed", a->posed,
                  "also write the solved pose as a GLB (as a3syn apply does; the scene beside it)");
  // Caps: a count or weight far beyond any useful value is a typo, not a request to run for
  // hours or to overflow; NaN and inf are never a setting.
  cmd->add_option("--steps", a->steps, "Adam steps (default 200 for one view, 100 for several)")
      ->check(CLI::Range(0, 20000));
  cmd->add_option("--lr", a->lr, "learning rate of A, translation and rotation")
      ->check(finite_in(0.0, 10.0))
      ->capture_default_str();
  cmd->add_option("--lr-scale", a->lr_scale, "learning rate of the log-scale")
      ->check(finite_in(0.0, 10.0))
      ->capture_default_str();
  cmd->add_option("--lambda-bc", a->lambda_bc, "weight of L_BC / L_MVBC")
      ->check(finite_in(0.0, 1e9))
      ->capture_default_str();
  cmd->add_option("--lambda-rp", a->lambda_rp, "weight of the rotation penalty L_RP")
      ->check(finite_in(0.0, 1e9))
      ->capture_default_str();
  cmd->add_option("--alpha", a->alpha, "rotation penalty base, alpha^level")
      ->check(finite_in(0.0, 100.0))
      ->capture_default_str();
  cmd->add_option("--lambda-pen", a->lambda_pen, "SDF push-out weight")
      ->check(finite_in(0.0, 1e9))
      ->capture_default_str();
  cmd->add_option("--lambda-contact", a->lambda_contact, "SDF pull-to-contact weight")
      ->check(finite_in(0.0, 1e9))
      ->capture_default_str();
  cmd->add_option("--preset", a->preset,
                  "robust (the default: our measured departures, docs/presets.md) or paper (the "
                  "paper's filters); the flags below override single values")
      ->check(CLI::IsMember({"paper", "robust"}))
      ->capture_default_str();
  cmd->add_option("--epsilon", a->epsilon,
                  "views with L_BC >= epsilon (pixels^2) at the start are dropped [1000]")
      ->check(finite_in(0.0, 1e12));
  cmd->add_option("--view-keep-ratio", a->keep_ratio,
                  "rescue rule: when epsilon keeps at most one of 3+ views, keep those below "
                  "this multiple of epsilon too (0 off) [paper 0, robust 3]")
      ->check(finite_in(0.0, 1e6));
  cmd->add_flag("--no-view-filter", a->no_view_filter, "keep every view whatever its loss");
  cmd->add_option("--tau", a->tau, "matches with a score below tau are dropped [0.5]")
      ->check(finite_in(-1e6, 1e6));
  cmd->add_option("--filter-passes", a->filter_passes,
                  "passes of the one-standard-deviation filter [paper 1, robust 2]")
      ->check(CLI::Range(0, 100));
  add_dof_flags(cmd, a->dof);
  cmd->callback([a] { run_fit(*a); });
}

}  // namespace a3syn::cli
