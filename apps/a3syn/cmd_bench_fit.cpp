// `a3syn bench speed fit`: time one fitting step. `a3syn bench fit`: the recovery report
// (exact targets, 200 + 100 steps, joint error per asset).
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <ctime>
#include <filesystem>
#include <numeric>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "a3syn/bench/recovery.h"
#include "a3syn/bench/step_benchmark.h"
#include "a3syn/core/errors.h"
#include "a3syn/core/file_io.h"
#include "a3syn/core/format.h"
#include "a3syn/optim/presets.h"
#include "a3syn/pipeline/posed_glb.h"
#include "a3syn/rig/placement_json.h"
#include "commands.h"
#include "dof_flags.h"
#include "load_object.h"

namespace a3syn::cli {

namespace {

double thread_cpu_ms() {
  timespec ts{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return ts.tv_sec * 1e3 + ts.tv_nsec * 1e-6;
}

struct SpeedArgs {
  std::string object;
  int iterations = 1000;
  double visible_fraction = 0.5;
  int sdf_resolution = 64;
  DegreesOfFreedomOptions dof;
};

void run_speed(const SpeedArgs& a) {
  if (a.iterations < 1) throw InvalidInput("--iterations must be at least 1");
  const RiggedAsset asset = load_object(a.object);
  StepBenchmark bench(asset, a.visible_fraction, a.sdf_resolution, a.dof);
  const bool quiet = common_flags().quiet;
  if (!quiet)
    std::printf(
        "object %s: %d vertices, %d bones (%d translated), %d visible vertices in %d bone "
        "clusters, %d below the floor, SDF %d^3\n",
        a.object.c_str(), bench.vertex_count(), bench.bone_count(), bench.translated_count(),
        bench.visible_count(), bench.cluster_count(), bench.penetrating(), a.sdf_resolution);
  for (int i = 0; i < std::min(a.iterations, 20); ++i) bench.step();  // warm caches
  // Ten batches; the machine is shared, so the best batch is the step's cost and the median
  // shows how much the neighbours took.
  const int batches = std::min(10, a.iterations);
  const int per = a.iterations / batches;
  std::vector<double> batch_ms, batch_cpu_ms;
  double loss = 0.0;
  for (int b = 0; b < batches; ++b) {
    const double c0 = thread_cpu_ms();
    const auto t0 = std::chrono::steady_clock::now();
    for (int i = 0; i < per; ++i) loss = bench.step();
    const auto t1 = std::chrono::steady_clock::now();
    batch_cpu_ms.push_back((thread_cpu_ms() - c0) / per);
    batch_ms.push_back(std::chrono::duration<double, std::milli>(t1 - t0).count() / per);
  }
  std::sort(batch_ms.begin(), batch_ms.end());
  std::sort(batch_cpu_ms.begin(), batch_cpu_ms.end());
  // The step runs on one thread. On a shared machine the wall clock also counts the time other
  // processes hold the core, so the figure is the thread's CPU time (median batch).
  const double ms = batch_cpu_ms[batch_cpu_ms.size() / 2];
  if (!quiet)
    std::printf(
        "iterations %d in %d batches, last loss %.6g; wall ms per step: median %.6f, best %.6f; "
        "thread CPU ms per step: median %.6f, best %.6f\n",
        per * batches, batches, loss, batch_ms[batch_ms.size() / 2], batch_ms.front(), ms,
        batch_cpu_ms.front());
  std::printf("ms_per_iteration %.6f\n", ms);
}

struct RecoveryArgs {
  std::vector<std::string> objects;
  std::string clip;
  double time = -1;
  unsigned seed = 1;
  int views = 4;
  double outliers = 0.0;
  int mirrored = -1;
  bool no_rp = false;
  std::string preset{preset_name(default_preset)};
  // Unset: the preset's value.
  std::optional<int> passes, min_vertices;
  std::optional<std::string> center;
  bool median_scale = false;
  std::optional<double> std_factor, keep_ratio;
  std::optional<std::string> stage1_depth;
  bool rotations_only = false;
  DegreesOfFreedomOptions dof;
  double lambda_tp = -1.0, lambda_seam = -1.0;
  int visibility_window = -1;
  bool stage1_translations = false;
  int stage1 = 200, stage2 = 100;
  std::string json;
  std::string write_targets;
  std::string write_posed;
};

RecoveryOptions recovery_options(const RecoveryArgs& a) {
  RecoveryOptions o;
  o.clip = a.clip;
  o.time = a.time;
  o.seed = a.seed;
  o.views = a.views;
  o.outlier_fraction = a.outliers;
  o.mirrored_view = a.mirrored;
  if (a.no_rp) o.fit.loss.lambda_rp = 0.0;
  o.rotations_only = a.rotations_only;
  o.dof = a.dof;
  if (a.rotations_only) o.dof.translate = false;
  if (a.lambda_tp >= 0.0) o.fit.loss.lambda_tp = a.lambda_tp;
  if (a.visibility_window >= 0) o.visibility.window = a.visibility_window;
  o.stage1_translations = a.stage1_translations;
  if (a.lambda_seam >= 0.0) o.fit.loss.lambda_seam = a.lambda_seam;
  const Preset preset = preset_from_name(a.preset);
  o.correspondence = correspondence_options(preset);
  o.view_filter = view_filter_options(preset);
  if (a.passes) o.correspondence.filter_passes = *a.passes;
  if (a.center)
    o.correspondence.center = *a.center == "median" ? FilterCenter::median : FilterCenter::mean;
  if (a.median_scale) o.correspondence.scale = FilterScale::median;
  if (a.std_factor) o.correspondence.std_factor = *a.std_factor;
  if (a.min_vertices) o.correspondence.min_vertices = *a.min_vertices;
  if (a.keep_ratio) o.view_filter.keep_ratio = *a.keep_ratio;
  o.stage1_fixed_depth = a.stage1_depth ? *a.stage1_depth == "fixed" : stage1_fixed_depth(preset);
  o.stage1_steps = a.stage1;
  o.stage2_steps = a.stage2;
  return o;
}

// --write-targets and --write-posed of one case (the last object's when several are given).
void write_case_files(const RecoveryArgs& a, const RiggedAsset& asset, const RecoveryOptions& o,
                      const RecoveryResult& r) {
  if (!a.write_targets.empty()) {
    // Inputs for `a3syn fit` from this case.
    const Articulation m(asset, rest_state(asset));
    const std::filesystem::path dir = a.write_targets;
    write_json_file(dir / "TARGETS.json", targets_to_json(r.targets, m), -1);
    write_json_file(dir / "PLACEMENT.json", similarity_to_json(r.initial.T));
  }
  if (!a.write_posed.empty()) {
    // The fitted pose, for `a3syn render`. Written as apply writes it (pipeline/posed_glb.h):
    // the fitted asset's articulation and translations are in its nodes, the similarity on
    // the armature root.
    const Articulation m(asset, rest_state(asset), degrees_of_freedom(asset, o.dof));
    const RiggedAsset fitted = fitted_asset(asset, m, r.stage2.parameters);
    Pose placed;
    placed.global = r.stage2.parameters.T;
    write_posed_glb(fitted, rest_state(fitted), placed, a.write_posed);
  }
}

void print_recovery_header() {
  std::printf("%-16s %6s %6s %5s %6s %8s %8s %8s %8s %8s %8s %8s  %s\n", "asset", "bones", "moved",
              "dofT", "vis0", "floor%", "init%", "1view%", "final%", "seam%", "leaf_deg",
              "leaf_tgt", "view L_BC at stage-2 start (kept?)");
}

void print_recovery_row(const std::string& name, const RecoveryResult& r) {
  std::string views;
  for (std::size_t c = 0; c < r.view_loss.size(); ++c)
    views += format(" %.1f%s", r.view_loss[c], r.view_kept[c] ? "" : "(dropped)");
  std::printf("%-16s %6zu %6d %5d %6d %8.3f %8.3f %8.3f %8.3f %8.3f %8.2f %8.2f %s%s%s\n",
              name.c_str(), r.final_angle_deg.size(), r.translated_bones, r.translation_dofs,
              r.visible_vertices, 100 * r.oracle_error, 100 * r.initial_error, 100 * r.stage1_error,
              100 * r.final_error, 100 * r.seam_gap, r.mean_leaf_angle_deg,
              r.mean_leaf_target_angle_deg, views.c_str(), r.stage2.diverged ? "  DIVERGED" : "",
              r.view_filter.status == ViewFilterStatus::none_passed ? "  NO VIEW PASSED" : "");
  std::fflush(stdout);
}

nlohmann::json recovery_row_json(const std::string& name, const RecoveryResult& r) {
  return {{"asset", name},
          {"bones", r.final_angle_deg.size()},
          {"body_length", r.body_length},
          {"initial_error", r.initial_error},
          {"representable_floor_error", r.oracle_error},
          {"translated_bones", r.translated_bones},
          {"translation_dofs", r.translation_dofs},
          {"counted_joints", r.counted_joints},
          {"max_seam_gap", r.seam_gap},
          {"representable_floor_seam_gap", r.oracle_seam_gap},
          {"single_view_error", r.stage1_error},
          {"final_error", r.final_error},
          {"mean_leaf_angle_deg", r.mean_leaf_angle_deg},
          {"mean_leaf_target_angle_deg", r.mean_leaf_target_angle_deg},
          {"view_loss", r.view_loss},
          {"view_kept", r.view_kept},
          {"final_angle_deg", r.final_angle_deg},
          {"target_angle_deg", r.target_angle_deg},
          {"stage2_final_bc", r.stage2.terms.bc},
          {"stage2_final_rp", r.stage2.terms.rp}};
}

void run_recovery_report(const RecoveryArgs& a) {
  nlohmann::json report = nlohmann::json::array();
  print_recovery_header();
  for (const std::string& path : a.objects) {
    const RiggedAsset asset = load_object(path);
    const RecoveryOptions o = recovery_options(a);
    const RecoveryResult r = run_recovery(asset, o);
    write_case_files(a, asset, o, r);
    const std::string name = std::filesystem::path(path).stem().string();
    print_recovery_row(name, r);
    report.push_back(recovery_row_json(name, r));
  }
  if (!a.json.empty()) write_json_file(a.json, report);
}

}  // namespace

void register_bench_speed_fit(CLI::App& speed) {
  auto args = std::make_shared<SpeedArgs>();
  CLI::App* cmd = speed.add_subcommand("fit",
                                       "time one single-view fitting step (LBS, projection, L_BC, "
                                       "L_RP, L_SDF, all gradients, Adam)");
  cmd->add_option("--object", args->object,
                  "rigged asset (.glb/.gltf/...) or \"example\" (built-in quadruped)")
      ->required();
  cmd->add_option("--iterations", args->iterations, "timed steps")->capture_default_str();
  cmd->add_option("--visible-fraction", args->visible_fraction, "share of vertices with targets")
      ->capture_default_str();
  cmd->add_option("--sdf-resolution", args->sdf_resolution, "SDF grid size per axis")
      ->capture_default_str();
  add_dof_flags(cmd, args->dof);
  cmd->callback([args] { run_speed(*args); });

  // `a3syn bench fit` beside `a3syn bench speed`.
  CLI::App* bench = speed.get_parent();
  auto rec = std::make_shared<RecoveryArgs>();
  CLI::App* rcmd = bench->add_subcommand("fit",
                                         "recovery with exact targets: clip pose under a random "
                                         "similarity, fit from rest with a yaw error, "
                                         "200 steps in one view + 100 in all views; prints the "
                                         "mean joint error in % of the body length");
  rcmd->add_option("--object", rec->objects,
                   "rigged assets (one or more; \"example\" = built-in quadruped)")
      ->required();
  rcmd->add_option("--clip", rec->clip, "target clip (default: the first)");
  rcmd->add_option("--time", rec->time, "clip time (default: 40% of the clip)");
  rcmd->add_option("--seed", rec->seed, "target similarity and cameras")->capture_default_str();
  rcmd->add_option("--stage2-views", rec->views, "stage 2: views per round")->capture_default_str();
  rcmd->add_option("--outliers", rec->outliers, "fraction of matches moved to random pixels")
      ->capture_default_str();
  rcmd->add_option("--mirror-view", rec->mirrored, "mirror this view's targets head-to-tail");
  rcmd->add_option("--stage1-steps", rec->stage1, "single-view steps")->capture_default_str();
  rcmd->add_option("--stage2-steps", rec->stage2, "multi-view steps")->capture_default_str();
  rcmd->add_flag("--rotations-only", rec->rotations_only,
                 "target: the clip's joint rotations only (rest translations and scales); fit: "
                 "rotations only (the behaviour before bone translations)");
  add_dof_flags(rcmd, rec->dof);
  rcmd->add_option("--lambda-tp", rec->lambda_tp, "weight of the bone-translation penalty");
  rcmd->add_option("--lambda-seam", rec->lambda_seam, "weight of the seam term");
  rcmd->add_flag("--stage1-translations", rec->stage1_translations,
                 "learn bone translations in the single-view stage too");
  rcmd->add_option("--visibility-window", rec->visibility_window,
                   "visibility: depth-buffer neighbourhood radius in pixels (render's option)");
  rcmd->add_option("--preset", rec->preset,
                   "robust (the default: our measured departures, docs/presets.md) or paper (the "
                   "paper's filters); the flags below override single values")
      ->check(CLI::IsMember({"paper", "robust"}))
      ->capture_default_str();
  rcmd->add_option("--stage1-depth", rec->stage1_depth,
                   "single-view stage: the object's depth along the camera axis fixed or free "
                   "[paper free, robust fixed]")
      ->check(CLI::IsMember({"fixed", "free"}));
  rcmd->add_option("--filter-passes", rec->passes,
                   "standard-deviation filter passes [paper 1, robust 2]");
  rcmd->add_option("--center", rec->center,
                   "centre of the standard-deviation filter [paper mean, robust median]")
      ->check(CLI::IsMember({"mean", "median"}));
  rcmd->add_flag("--median-scale", rec->median_scale,
                 "filter scale: median distance to the centre (default: root mean square)");
  rcmd->add_option("--std-factor", rec->std_factor, "filter radius in deviations [1]");
  rcmd->add_option("--view-keep-ratio", rec->keep_ratio,
                   "view filter rescue rule: when epsilon keeps at most one of 3+ views, keep "
                   "those below this multiple of epsilon too (0 off) [paper 0, robust 3]");
  rcmd->add_option("--min-vertices", rec->min_vertices,
                   "bones with fewer surviving matches are left out [paper 1, robust 2]");
  rcmd->add_flag("--no-rp", rec->no_rp, "drop the rotation penalty (lambda_RP = 0)");
  rcmd->add_option("--json-out", rec->json, "write the numbers to this JSON file");
  rcmd->add_option("--write-targets", rec->write_targets,
                   "write TARGETS.json and PLACEMENT.json of the case into this folder");
  rcmd->add_option("--write-posed", rec->write_posed,
                   "write the fitted pose as a GLB (render it with `a3syn render`)");
  rcmd->callback([rec] { run_recovery_report(*rec); });
}

}  // namespace a3syn::cli
