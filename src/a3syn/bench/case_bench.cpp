#include "a3syn/bench/case_bench.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <limits>
#include <map>
#include <memory>
#include <optional>

#include "a3syn/asset/load.h"
#include "a3syn/bench/contact_sheet.h"
#include "a3syn/bench/match_audit.h"
#include "a3syn/bench/pose_error.h"
#include "a3syn/core/bounding_box.h"
#include "a3syn/core/errors.h"
#include "a3syn/core/file_io.h"
#include "a3syn/core/format.h"
#include "a3syn/core/json_values.h"
#include "a3syn/core/png_io.h"
#include "a3syn/corr/classical_features.h"
#include "a3syn/pipeline/cases.h"
#include "a3syn/pipeline/feature_correspondence.h"
#include "a3syn/pipeline/job.h"
#include "a3syn/pipeline/oracle_source.h"
#include "a3syn/rig/clip_sampling.h"
#include "a3syn/rig/posed_mesh.h"
#include "a3syn/rig/rig_checks.h"
#include "a3syn/scene/scene_mesh.h"

namespace a3syn {

using nlohmann::json;

Ablation ablation_from_name(const std::string& n) {
  if (n == "none") return Ablation::none;
  if (n == "no-rp") return Ablation::no_rp;
  if (n == "no-mv") return Ablation::no_mv;
  if (n == "sv-only") return Ablation::sv_only;
  if (n == "no-sdf") return Ablation::no_sdf;
  throw InvalidInput("unknown ablation \"" + n + "\" (none, no-rp, no-mv, sv-only, no-sdf)");
}

std::string ablation_name(Ablation a) {
  switch (a) {
    case Ablation::no_rp:
      return "no-rp";
    case Ablation::no_mv:
      return "no-mv";
    case Ablation::sv_only:
      return "sv-only";
    case Ablation::no_sdf:
      return "no-sdf";
    case Ablation::none:
      break;
  }
  return "none";
}

std::string ablation_row(Ablation a) {
  switch (a) {
    case Ablation::no_rp:
      return "without rotation penalty";
    case Ablation::no_mv:
      return "one view per stage-2 round";
    case Ablation::sv_only:
      return "single-view only";
    case Ablation::no_sdf:
      return "without SDF";
    case Ablation::none:
      break;
  }
  return "full";
}

CaseFeatures case_features_from_name(const std::string& n) {
  if (n == "ids") return CaseFeatures::ids;
  if (n == "classical") return CaseFeatures::classical;
  if (n == "torchscript") return CaseFeatures::torchscript;
  throw InvalidInput("unknown features \"" + n + "\" (ids, classical, torchscript)");
}

std::string case_features_name(CaseFeatures f) {
  if (f == CaseFeatures::torchscript) return "torchscript";
  return f == CaseFeatures::classical ? "classical" : "ids";
}

void check_bench_options(const CaseBenchOptions& b) {
  if (b.rematch_classical && b.features != CaseFeatures::classical)
    throw InvalidInput(
        "--classical-rematch-* give the classical extractor of the re-match calls: they need "
        "--features classical");
  if (b.features == CaseFeatures::ids) {
    if (b.audit_matches)
      throw InvalidInput(
          "--audit-matches compares a feature matcher with the exact matches: it needs "
          "--features classical or torchscript");
    return;
  }
  if (b.features == CaseFeatures::torchscript && !b.make_extractor)
    throw InvalidInput(
        "--features torchscript needs --feature-model FILE (a TorchScript DINOv2; "
        "docs/features.md shows how to export one)");
  const MatchCorruption& c = b.corruption;
  const auto refuse = [&](const char* flag) {
    throw InvalidInput(std::string(flag) + " corrupts the exact id matches, which --features " +
                       case_features_name(b.features) +
                       " does not use (it matches the images); leave it out, or perturb the "
                       "images with --relight");
  };
  if (c.outliers > 0) refuse("--outliers");
  if (c.jitter_px > 0) refuse("--jitter");
  if (c.swap_limbs > 0) refuse("--swap-limbs");
  // Mirroring moves the oracle's vertex pixels, not its images: the matcher would not see it.
  if (c.mirror_views > 0) refuse("--mirror-views");
}

PipelineOptions effective_options(const CaseBenchOptions& b) {
  PipelineOptions o = b.pipeline;
  switch (b.ablation) {
    case Ablation::no_rp:
      o.fit.loss.lambda_rp = 0.0;
      break;
    case Ablation::no_mv:
      o.stage2.views = 1;
      break;
    case Ablation::sv_only:
      o.stage2.rounds = 0;
      break;
    case Ablation::no_sdf:
      o.fit.loss.sdf.lambda_penetration = 0.0;
      o.fit.loss.sdf.lambda_contact = 0.0;
      o.settle_contact = false;
      break;
    case Ablation::none:
      break;
  }
  return o;
}

namespace {
// A classical extractor's options where they depart from the defaults (the box scales aside),
// so earlier runs' resume keys stay valid.
json classical_departures(const ClassicalFeatureOptions& o) {
  const ClassicalFeatureOptions d;
  json f = json::object();
  if (o.signed_orientation != d.signed_orientation) f["signed_orientation"] = o.signed_orientation;
  if (o.background_delta_e != d.background_delta_e) f["background_delta_e"] = o.background_delta_e;
  if (o.log_chroma != d.log_chroma) f["log_chroma"] = o.log_chroma;
  if (o.chroma_gradients != d.chroma_gradients) f["chroma_gradients"] = o.chroma_gradients;
  if (o.lightness_weight != d.lightness_weight) f["lightness_weight"] = o.lightness_weight;
  return f;
}
}  // namespace

json bench_settings(const CaseBenchOptions& b) {
  const MatchCorruption& c = b.corruption;
  json settings = {{"preset", preset_name(b.pipeline.preset)},
                   {"ablation", ablation_name(b.ablation)},
                   {"corruption",
                    {{"label", c.label()},
                     {"outliers", c.outliers},
                     {"jitter_px", c.jitter_px},
                     {"swap_limbs", c.swap_limbs},
                     {"mirror_views", c.mirror_views},
                     {"seed", c.seed}}},
                   {"oracle_supersample", b.oracle_supersample},
                   {"pipeline", options_json(effective_options(b))}};
  // Only when not the defaults, so the resume keys of earlier exact runs stay valid.
  if (b.features != CaseFeatures::ids) settings["features"] = case_features_name(b.features);
  if (b.audit_matches) settings["audit_matches"] = true;  // reruns a case finished without
  if (b.features == CaseFeatures::torchscript) settings["feature_model"] = b.feature_model;
  if (b.features != CaseFeatures::ids) {
    // Only the departures from the defaults, so earlier runs' resume keys stay valid.
    const FeatureMatchOptions dm;
    json f;
    if (b.features == CaseFeatures::classical) {
      f.update(classical_departures(b.classical));
      if (b.rematch_classical) {
        json r = classical_departures(*b.rematch_classical);
        r["scales"] = b.rematch_classical->scales;
        f["rematch_classical"] = r;
      }
    }
    if (b.matching.ratio != dm.ratio) f["ratio"] = b.matching.ratio;
    if (b.matching.search_px != dm.search_px) f["search_px"] = b.matching.search_px;
    if (b.matching.rematch_search_px != dm.rematch_search_px)
      f["rematch_search_px"] = b.matching.rematch_search_px;
    if (b.matching.rematch_shrink != dm.rematch_shrink)
      f["rematch_shrink"] = b.matching.rematch_shrink;
    if (b.matching.kinematic_px != dm.kinematic_px) {
      f["kinematic_px"] = b.matching.kinematic_px;
      f["kinematic_inlier_px"] = b.matching.kinematic_inlier_px;
    }
    if (f.contains("search_px") || f.contains("rematch_search_px"))
      f["search_centre"] = search_centre_name(b.matching.search_centre);
    if (!f.empty()) settings["feature_options"] = f;
  }
  if (b.relight) {
    const RelightOptions& r = b.relighting;
    settings["relight"] = {{"azimuth_spread_deg", r.azimuth_spread_deg},
                           {"elevation_deg", {r.elevation_min_deg, r.elevation_max_deg}},
                           {"diffuse_spread", r.diffuse_spread},
                           {"ambient_spread", r.ambient_spread},
                           {"tint_spread", r.tint_spread},
                           {"background", r.background}};
  }
  return settings;
}

std::vector<std::string> case_ids(const std::filesystem::path& file) {
  const json j = read_json_file(file);
  if (!json_string_is(j, "format", "a3syn-cases/1") || !j.contains("cases") ||
      !j["cases"].is_array())
    throw InvalidInput(file.string() + ": not an a3syn-cases/1 file with a 'cases' array");
  std::vector<std::string> ids;
  for (const json& c : j["cases"]) {
    if (!c.is_object() || !c.contains("id") || !c["id"].is_string())
      throw InvalidInput(file.string() + ": a case without a string 'id'");
    ids.push_back(c["id"].get<std::string>());
  }
  return ids;
}

std::vector<std::string> shard_ids(const std::vector<std::string>& ids, int index, int count) {
  if (count < 1 || index < 1 || index > count)
    throw InvalidInput("shard " + std::to_string(index) + "/" + std::to_string(count) +
                       ": I/N needs 1 <= I <= N");
  std::vector<std::string> out;
  for (std::size_t k = 0; k < ids.size(); ++k)
    if (static_cast<int>(k % count) == index - 1) out.push_back(ids[k]);
  return out;
}

namespace {

using Clock = std::chrono::steady_clock;

std::uint64_t id_hash(const std::string& s) {
  std::uint64_t h = 1469598103934665603ull;
  for (unsigned char c : s) h = (h ^ c) * 1099511628211ull;
  return h;
}

//! World-space joints and vertices of parameters p on model.
struct Posed {
  std::vector<Vec3> joints, vertices;
};
Posed pose_of(const Articulation& m, const FitParameters& p) {
  ChainState st;
  chain_forward_matrices(m, p, st);
  chain_forward_vertices(m, st);
  return {bone_positions(m, st), std::move(st.y)};
}

//! The error block of one pose against the target.
json errors(const Posed& p, const Posed& target, const std::vector<int>& counted,
            double body_length, const PhysicalMetrics& metrics) {
  const double je = mean_joint_error(p.joints, target.joints, counted);
  const double ve = mean_point_error(p.vertices, target.vertices);
  return {{"joint_error_m", je},
          {"joint_error_pct", 100.0 * je / body_length},
          {"vertex_error_pct", 100.0 * ve / body_length},
          {"non_collision", metrics.non_collision},
          {"contact", metrics.contact}};
}

//! Steps, views dropped and wall time per stage from the pipeline's stage records.
void stage_details(const PipelineResult& r, json& score) {
  int steps = 0, views = 0, dropped = 0;
  json seconds = json::object();
  for (const json& s : r.stages) {
    steps += s.value("steps_done", 0);
    const std::string name = s.value("name", "stage");
    if (s.contains("seconds")) seconds[name] = s["seconds"];
    if (!s.contains("attempts")) continue;
    for (const json& a : s["attempts"])
      for (const json& v : a.value("views", json::array())) {
        ++views;
        if (!v.value("kept", false)) ++dropped;
      }
  }
  score["steps"] = steps;
  score["stage2_views"] = views;
  score["views_dropped"] = dropped;
  score["stage_seconds"] = seconds;
}

// The score of an earlier run with the same settings, if one was written.
std::optional<json> finished_score(const std::filesystem::path& score_file,
                                   const std::string& settings_key) {
  if (!std::filesystem::exists(score_file)) return std::nullopt;
  json done = read_json_file(score_file);
  if (done.value("settings_key", "") != settings_key) return std::nullopt;
  return done;
}

// What scoring reads of the case, after the solve and apart from it: the solver only ever
// sees the oracle's renders of the target.
struct CaseScoring {
  Posed target_pose, initial_pose;
  std::vector<int> counted;  //!< bones in the joint error
  double body_length = 0;
};

CaseScoring case_scoring(const RiggedAsset& asset, const Articulation& model,
                         const CaseTarget& target, const CaseInputs& in) {
  CaseScoring sc;
  const Articulation target_model(asset, sample_clip(asset, target.clip, target.time));
  sc.target_pose =
      pose_of(target_model, rest_parameters(target_model.bone_count(), target.placement));
  sc.counted = weighted_bones(model);
  sc.body_length =
      bounding_box(pose_of(model, rest_parameters(model, Similarity{})).vertices).longest_side() *
      target.placement.scale();
  sc.initial_pose = pose_of(model, rest_parameters(model, in.initial));
  return sc;
}

// The pipeline's services for one case: oracle renders of the target (optionally mirrored)
// and exact ids (optionally corrupted). Built once the job has the scene's SDF, which the
// physical metrics of the initial and the target pose read too.
struct CaseServices {
  CaseServices(const RiggedAsset& asset, const TriangleMesh& scene, const Articulation& model,
               const CaseTarget& target, const CaseScoring& scoring, const CaseBenchOptions& b,
               const MatchCorruption& corruption, const PipelineOptions& o, const json& settings)
      : asset(asset),
        scene(scene),
        model(model),
        target(target),
        scoring(scoring),
        b(b),
        corruption(corruption),
        o(o),
        settings(settings) {}

  PipelineServices prepare(const PreparedScene& job) {
    initial_metrics = physical_metrics(job.sdf, scoring.initial_pose.vertices, o.metrics);
    target_metrics = physical_metrics(job.sdf, scoring.target_pose.vertices, o.metrics);
    target_min_psi = std::numeric_limits<double>::infinity();
    for (const Vec3& v : scoring.target_pose.vertices)
      target_min_psi = std::min(target_min_psi, job.sdf.sample(v));
    std::optional<OracleRelight> relight;
    if (b.relight) relight = OracleRelight{b.relighting, corruption.seed};
    oracle =
        std::make_unique<OracleProposalSource>(asset, scene, target, b.oracle_supersample, relight);
    ProposalSource* source = oracle.get();
    if (corruption.mirror_views > 0) {
      mirror = std::make_unique<MirroringProposalSource>(*oracle, model, corruption.mirror_views,
                                                         corruption.seed);
      source = mirror.get();
    }
    Correspondence* corr = &ids;
    if (b.features != CaseFeatures::ids) {
      std::unique_ptr<FeatureExtractor> extractor =
          b.features == CaseFeatures::classical
              ? std::make_unique<ClassicalFeatureExtractor>(b.classical)
              : b.make_extractor();
      std::unique_ptr<FeatureExtractor> fine;
      if (b.features == CaseFeatures::classical && b.rematch_classical)
        fine = std::make_unique<ClassicalFeatureExtractor>(*b.rematch_classical);
      features = std::make_unique<FeatureCorrespondence>(std::move(extractor), b.matching,
                                                         std::move(fine));
      corr = features.get();
      if (b.audit_matches) {
        std::vector<std::string> names;
        for (int n : model.bone_node()) names.push_back(asset.nodes[n].name);
        audit = std::make_unique<AuditingCorrespondence>(
            *features, model.vertex_bone(), model.bone_count(), names, o.correspondence);
        corr = audit.get();
      }
    }
    if (corruption.outliers > 0 || corruption.jitter_px > 0 || corruption.swap_limbs > 0) {
      corrupted = std::make_unique<CorruptedCorrespondence>(ids, asset, model, corruption);
      corr = corrupted.get();
    }
    return PipelineServices{source,
                            corr,
                            nullptr,
                            nullptr,
                            {},
                            {{"proposals", {{"name", "oracle"}, {"settings", source->settings()}}},
                             {"correspondence", {{"name", corr->name()}}},
                             {"corruption", settings["corruption"]}}};
  }

  const RiggedAsset& asset;
  const TriangleMesh& scene;
  const Articulation& model;
  const CaseTarget& target;
  const CaseScoring& scoring;
  const CaseBenchOptions& b;
  const MatchCorruption& corruption;
  const PipelineOptions& o;
  const json& settings;
  std::unique_ptr<OracleProposalSource> oracle;
  std::unique_ptr<MirroringProposalSource> mirror;
  IdsCorrespondence ids;
  std::unique_ptr<FeatureCorrespondence> features;
  std::unique_ptr<AuditingCorrespondence> audit;
  std::unique_ptr<CorruptedCorrespondence> corrupted;
  PhysicalMetrics initial_metrics, target_metrics;
  double target_min_psi = 0;
};

JobRequest case_request(const RiggedAsset& asset, const TriangleMesh& scene, const CaseInputs& in,
                        const std::string& id, const std::filesystem::path& dir,
                        const std::string& settings_key, const json& settings,
                        const CaseBenchOptions& b) {
  JobRequest req;
  req.asset = &asset;
  req.scene = &scene;
  req.placement = in.initial;
  req.out = dir;
  req.key = file_hash(in.object) + file_hash(in.scene) + settings_key;
  req.description.object = in.object.string();
  req.description.scene = in.scene.string();
  req.description.prompt = in.prompt;
  req.description.case_id = id;
  req.description.placement = {{"from", "case"}, {"location", vec3_json(in.location)}};
  req.description.backends = {{"proposals", "oracle"},
                              {"correspondence", case_features_name(b.features)},
                              {"verifier", "none"},
                              {"corruption", settings["corruption"]}};
  if (b.relight) req.description.backends["relight"] = settings["relight"];
  return req;
}

// The result's articulation: the pipeline's own (rotations, plus translations when it solved
// some, which need the rig's translation degrees of freedom, kept in `translated`).
const Articulation& result_articulation(const RiggedAsset& asset, const RigState& rest,
                                        const Articulation& model, const PipelineResult& r,
                                        const std::string& id,
                                        std::unique_ptr<Articulation>& translated) {
  if (r.parameters.D.empty()) return model;
  translated = std::make_unique<Articulation>(asset, rest, degrees_of_freedom(asset));
  if (translated->translated_count() != static_cast<int>(r.parameters.D.size()))
    throw SolverError(id + ": the result has " + std::to_string(r.parameters.D.size()) +
                      " bone translations, the rig's default degrees of freedom " +
                      std::to_string(translated->translated_count()));
  return *translated;
}

// score.json of the case but for settings_key.
json case_score(const std::string& id, const CaseScoring& sc, const Posed& result_pose,
                const PipelineResult& r, const CaseServices& svc, double seconds) {
  json score = errors(result_pose, sc.target_pose, sc.counted, sc.body_length, r.metrics);
  score["id"] = id;
  score["seconds"] = seconds;
  score["airborne"] = svc.target_min_psi > 0.02 * sc.body_length;
  score["body_length_m"] = sc.body_length;
  score["counted_joints"] = sc.counted.size();
  score["initial"] =
      errors(sc.initial_pose, sc.target_pose, sc.counted, sc.body_length, svc.initial_metrics);
  score["target"] = {{"non_collision", svc.target_metrics.non_collision},
                     {"contact", svc.target_metrics.contact},
                     {"min_psi_m", svc.target_min_psi}};
  stage_details(r, score);
  if (svc.mirror) score["mirrored_views"] = svc.mirror->mirrored_views();
  if (svc.corrupted) score["swapped_limb_pairs"] = svc.corrupted->swapped_pairs();
  if (svc.audit) score["match_audit"] = svc.audit->record()["summary"];
  return score;
}

}  // namespace

json run_bench_case(const std::filesystem::path& cases_file, const std::filesystem::path& root,
                    const std::string& id, const std::filesystem::path& out,
                    const CaseBenchOptions& b,
                    const std::function<void(int, const std::string&)>& log) {
  check_bench_options(b);
  const json settings = bench_settings(b);
  const std::string settings_key = stable_hash(settings.dump());
  const std::filesystem::path dir = out / id;
  const std::filesystem::path score_file = dir / "score.json";
  if (std::optional<json> done = finished_score(score_file, settings_key)) {
    if (log) log(0, id + ": finished earlier, not run again");
    return *done;
  }
  const auto t0 = Clock::now();
  const CaseInputs in = read_case(cases_file, root, id);
  const RiggedAsset asset = load_asset(in.object);
  if (asset.skins.empty()) throw UnusableRig(in.object.string() + ": the asset has no skin");
  if (any_failed(check_rig(asset)))
    throw UnusableRig(in.object.string() + ": rig checks failed (see a3syn check)");
  const TriangleMesh scene = load_scene_mesh(in.scene);
  const PipelineOptions o = effective_options(b);

  const CaseTarget target = read_case_target(cases_file, id);
  const RigState rest = rest_state(asset);
  const Articulation model(asset, rest);
  const CaseScoring scoring = case_scoring(asset, model, target, in);

  MatchCorruption corruption = b.corruption;
  corruption.seed = b.corruption.seed ^ id_hash(id);
  CaseServices svc(asset, scene, model, target, scoring, b, corruption, o, settings);
  const auto prefixed = [&](int level, const std::string& line) {
    if (log) log(level, id + ": " + line);
  };
  const JobOutcome outcome = run_job(
      case_request(asset, scene, in, id, dir, settings_key, settings, b), o,
      [&](const PreparedScene& job, const std::filesystem::path&) { return svc.prepare(job); },
      prefixed);
  const PipelineResult& r = outcome.result;

  std::unique_ptr<Articulation> translated;
  const Posed result_pose =
      pose_of(result_articulation(asset, rest, model, r, id, translated), r.parameters);
  json score = case_score(id, scoring, result_pose, r, svc,
                          std::chrono::duration<double>(Clock::now() - t0).count());
  if (b.contact_sheet && svc.oracle) {
    TriangleMesh result_mesh = posed_mesh(asset, rest);
    result_mesh.vertices = result_pose.vertices;
    // The sheet compares poses: the target under the usual light, also when the run was relit.
    OracleProposalSource plain(asset, scene, target, b.oracle_supersample);
    write_png(
        dir / "contact_sheet.png",
        contact_sheet(plain, result_mesh, scene, scoring.target_pose.vertices, target.placement));
  }
  if (svc.audit) write_json_file(dir / "match_audit.json", svc.audit->record());
  score["settings_key"] = settings_key;
  write_json_file(score_file, score);
  if (log)
    log(0, id + ": joint error " + std::to_string(score["joint_error_pct"].get<double>()) +
               "% of the body length, non-collision " + std::to_string(r.metrics.non_collision) +
               ", contact " + std::to_string(r.metrics.contact));
  return score;
}

namespace {

double mean_of(const json& cases, const std::function<double(const json&)>& f) {
  double s = 0;
  for (const json& c : cases) s += f(c);
  return cases.empty() ? 0.0 : s / static_cast<double>(cases.size());
}

json block_summary(const json& cases, const std::string& block) {
  const auto at = [&](const json& c) -> const json& { return block.empty() ? c : c.at(block); };
  std::vector<double> pct;
  for (const json& c : cases) pct.push_back(at(c).at("joint_error_pct").get<double>());
  std::sort(pct.begin(), pct.end());
  json grounded = json::array(), airborne = json::array();
  for (const json& c : cases) (c.value("airborne", false) ? airborne : grounded).push_back(c);
  const auto num = [&](const char* key) {
    return [&, key](const json& c) { return at(c).at(key).get<double>(); };
  };
  double min_nc = 1.0;
  for (const json& c : cases) min_nc = std::min(min_nc, at(c).at("non_collision").get<double>());
  json s = {{"joint_error_pct", mean_of(cases, num("joint_error_pct"))},
            {"joint_error_pct_median", pct.empty() ? 0.0 : pct[pct.size() / 2]},
            {"joint_error_pct_max", pct.empty() ? 0.0 : pct.back()},
            {"joint_error_m", mean_of(cases, num("joint_error_m"))},
            {"vertex_error_pct", mean_of(cases, num("vertex_error_pct"))},
            {"non_collision", mean_of(cases, num("non_collision"))},
            {"non_collision_min", min_nc},
            {"contact_grounded", mean_of(grounded, num("contact"))},
            {"contact_airborne", mean_of(airborne, num("contact"))},
            {"contact_all", mean_of(cases, num("contact"))},
            {"airborne_cases", airborne.size()}};
  return s;
}

std::string f3(double v) { return format("%.3f", v); }
std::string f2(double v) { return format("%.2f", v); }

std::string row(const std::string& name, const json& s) {
  return "| " + name + " | " + f2(s["joint_error_pct"]) + "% | " + f2(s["joint_error_pct_median"]) +
         "% | " + f2(s["joint_error_pct_max"]) + "% | " + f3(s["joint_error_m"]) + " | " +
         f2(s["vertex_error_pct"]) + "% | " + f3(s["non_collision"]) + " | " +
         f2(s["contact_grounded"]) + " | " +
         (s.value("airborne_cases", 0) > 0 ? f2(s["contact_airborne"]) : std::string("-")) + " |\n";
}

const char* kHeader =
    "| method | joint error (mean) | median | worst | joint error m | vertex error | "
    "non-collision | contact (grounded) | contact (airborne) |\n"
    "| --- | --- | --- | --- | --- | --- | --- | --- | --- |\n";

// "exact", "outliers 0.2", "classical", "classical, relit", ...
std::string matches_label(const json& settings) {
  std::string l = settings.contains("features") ? settings["features"].get<std::string>()
                                                : settings["corruption"].value("label", "exact");
  if (settings.contains("relight")) l += ", relit";
  return l;
}

std::string run_label(const json& settings) {
  const Ablation a = ablation_from_name(settings.value("ablation", "none"));
  std::string l = ablation_row(a);
  const std::string c = matches_label(settings);
  if (c != "exact") l += ", " + c;
  if (settings.value("preset", "paper") != "paper") l += " (" + settings.value("preset", "") + ")";
  return l;
}

}  // namespace

json bench_summary(const json& cases) {
  json s = block_summary(cases, "");
  s["initial"] = block_summary(cases, "initial");
  double secs = 0;
  for (const json& c : cases) secs += c.value("seconds", 0.0);
  s["cases"] = cases.size();
  s["case_seconds_sum"] = secs;
  return s;
}

json bench_document(json cases, const json& settings, double wall_seconds) {
  // A braced list of one case, bench_document({c}, ...), is that case itself under clang (a
  // copy) and an array of it under GCC: say so rather than sort an object's members.
  if (cases.is_null()) cases = json::array();
  if (!cases.is_array()) throw InvalidInput("bench document: the cases must be a JSON array");
  std::sort(cases.begin(), cases.end(),
            [](const json& a, const json& b) { return a["id"] < b["id"]; });
  json s = bench_summary(cases);
  s["settings"] = settings;
  s["wall_seconds"] = wall_seconds;
  return {{"cases", cases}, {"summary", s}};
}

std::string bench_markdown(const json& bench) {
  const json& s = bench.at("summary");
  std::string md = "# a3syn bench cases\n\n" + std::to_string(s["cases"].get<int>()) + " cases (" +
                   std::to_string(s["airborne_cases"].get<int>()) +
                   " airborne: contact reported apart), preset " +
                   s["settings"].value("preset", "paper") + ", correspondences " +
                   matches_label(s["settings"]) + ", wall " + f2(s.value("wall_seconds", 0.0)) +
                   " s.\n\nJoint errors are mean world-space "
                   "joint position errors over the bones carrying skin weight, in % of the "
                   "target's body length.\n\n";
  md += kHeader;
  md += row("Initial", s["initial"]);
  md += row(run_label(s["settings"]), s);
  md +=
      "\n| case | joint error | joint error m | vertex error | non-collision | contact | "
      "airborne | initial joint error | views dropped | seconds |\n"
      "| --- | --- | --- | --- | --- | --- | --- | --- | --- | --- |\n";
  for (const json& c : bench.at("cases"))
    md += "| " + c["id"].get<std::string>() + " | " + f2(c["joint_error_pct"]) + "% | " +
          f3(c["joint_error_m"]) + " | " + f2(c["vertex_error_pct"]) + "% | " +
          f3(c["non_collision"]) + " | " + f2(c["contact"]) + " | " +
          (c.value("airborne", false) ? "yes" : "no") + " | " +
          f2(c["initial"]["joint_error_pct"]) + "% | " +
          std::to_string(c.value("views_dropped", 0)) + "/" +
          std::to_string(c.value("stage2_views", 0)) + " | " + f2(c["seconds"]) + " |\n";
  return md;
}

std::string bench_table_markdown(const std::vector<json>& benches) {
  if (benches.empty()) throw InvalidInput("bench table: no runs given");
  const std::map<std::string, int> order = {
      {"sv-only", 0}, {"no-mv", 1}, {"no-rp", 2}, {"no-sdf", 3}, {"none", 4}};
  std::vector<const json*> runs;
  runs.reserve(benches.size());
  for (const json& b : benches) runs.push_back(&b);
  std::stable_sort(runs.begin(), runs.end(), [&](const json* a, const json* b) {
    return order.at((*a)["summary"]["settings"].value("ablation", "none")) <
           order.at((*b)["summary"]["settings"].value("ablation", "none"));
  });
  std::string md = kHeader;
  md += row("Initial", benches.front()["summary"]["initial"]);
  for (const json* b : runs) md += row(run_label((*b)["summary"]["settings"]), (*b)["summary"]);
  return md;
}

json merge_benches(const std::vector<json>& benches) {
  if (benches.empty()) throw InvalidInput("bench merge: no outputs given");
  const json& settings = benches.front().at("summary").at("settings");
  json cases = json::array();
  std::map<std::string, int> seen;
  double wall = 0;
  for (const json& b : benches) {
    if (b.at("summary").at("settings") != settings)
      throw InvalidInput("bench merge: the outputs were run with different settings (" +
                         run_label(settings) + " against " + run_label(b["summary"]["settings"]) +
                         ")");
    wall = std::max(wall, b["summary"].value("wall_seconds", 0.0));
    for (const json& c : b.at("cases")) {
      const std::string id = c.at("id").get<std::string>();
      if (seen[id]++) throw InvalidInput("bench merge: case " + id + " is in two outputs");
      cases.push_back(c);
    }
  }
  return bench_document(cases, settings, wall);
}

}  // namespace a3syn
