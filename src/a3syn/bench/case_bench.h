#pragma once
// `a3syn bench cases` (issue 12, docs/benchmark.md): every case of a cases file solved by the
// whole pipeline with the `oracle` proposal source (the only reader of the case's target
// while solving) and the exact `ids` correspondence, optionally corrupted; then the result
// scored against the target: joint and vertex error, non-collision, contact, wall time.
// Each case lands in OUT/<id>/ (the pipeline's outputs, score.json, contact_sheet.png); a
// case with a score.json of the same settings is not run again.
#include <filesystem>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "a3syn/bench/corrupted_services.h"
#include "a3syn/corr/classical_features.h"
#include "a3syn/corr/feature_matching.h"
#include "a3syn/optim/presets.h"
#include "a3syn/pipeline/pipeline.h"
#include "a3syn/render/relight.h"

namespace a3syn {

//! What is taken out of the full method (docs/benchmark.md).
enum class Ablation {
  none,     //!< the full method
  no_rp,    //!< lambda_RP = 0
  no_mv,    //!< stage 2 rounds run, each on one view instead of four
  sv_only,  //!< stage 1 only (no stage 2)
  no_sdf,   //!< lambda_pen = lambda_no-contact = 0 and no settling to contact
};

//! "none", "no-rp", "no-mv", "sv-only", "no-sdf"; InvalidInput naming the word otherwise.
Ablation ablation_from_name(const std::string& name);
std::string ablation_name(Ablation a);
//! The row label of the paper-style table ("full", "single-view only", ...).
std::string ablation_row(Ablation a);

//! Where the pipeline's matches come from (docs/benchmark.md `--features`).
enum class CaseFeatures {
  ids,        //!< exact: every vertex's own pixel in the oracle's render
  classical,  //!< the weight-free feature matcher on the images (corr/classical_features.h)
  //! the same matcher on a learned extractor's maps (the user's TorchScript file, DINOv2):
  //! CaseBenchOptions::make_extractor makes it
  torchscript,
};

//! "ids", "classical", "torchscript"; InvalidInput naming the word otherwise.
CaseFeatures case_features_from_name(const std::string& name);
std::string case_features_name(CaseFeatures f);

struct CaseBenchOptions {
  //! Before the ablation; its preset (pipeline_presets.h) is the caller's choice.
  PipelineOptions pipeline;
  Ablation ablation = Ablation::none;
  MatchCorruption corruption;  //!< seed is mixed with each case's id
  CaseFeatures features = CaseFeatures::ids;
  //! The oracle renders every proposal view under its own light, background and object tint
  //! (render/relight.h), drawn from corruption.seed mixed with the case's id.
  bool relight = false;
  RelightOptions relighting;
  int oracle_supersample = 1;  //!< the oracle's renders (the pipeline's own: pipeline.supersample)
  bool contact_sheet = true;
  //! With features: every view's per-bone targets are also compared with the exact ones
  //! (bench/match_audit.h), into OUT/<id>/match_audit.json and the score's match_audit.
  bool audit_matches = false;
  ClassicalFeatureOptions classical;  //!< features == classical: the extractor's options
  //! features == classical: the options of the guided re-match calls' extractor
  //! (FeatureCorrespondence's rematch_extractor); none: the first match's extractor for every
  //! call.
  std::optional<ClassicalFeatureOptions> rematch_classical;
  FeatureMatchOptions matching;  //!< with features: the matcher's options
  //! features == torchscript: makes the extractor, once per case. The app opens the user's
  //! --feature-model through backends/torch_backends.h (bench does not see backends).
  std::function<std::unique_ptr<FeatureExtractor>()> make_extractor;
  //! features == torchscript: the model as the settings name it (file and input options), so
  //! a case finished with another model is not taken for this one's on --resume.
  std::string feature_model;
};

//! InvalidInput when the options do not go together: the match corruptions (outliers, jitter,
//! limb swaps, mirrored views) move exact id matches, so they are refused with features;
//! torchscript features need make_extractor.
void check_bench_options(const CaseBenchOptions& options);

//! pipeline with the ablation applied.
PipelineOptions effective_options(const CaseBenchOptions& options);

//! The settings as JSON (bench.json's summary.settings; the resume key of a case).
nlohmann::json bench_settings(const CaseBenchOptions& options);

//! The ids of a cases file, in file order. InvalidInput for a malformed file.
std::vector<std::string> case_ids(const std::filesystem::path& cases_file);

//! The deterministic slice I of N (1-based): the ids at positions k with k % N == I - 1.
//! InvalidInput unless 1 <= I <= N.
std::vector<std::string> shard_ids(const std::vector<std::string>& ids, int index, int count);

//! Runs (or, when OUT/<id>/score.json has the same settings, reads) one case; returns its
//! score (bench.json's case object plus details). UnusableRig, InvalidInput, SolverError as
//! `a3syn pose` raises them.
nlohmann::json run_bench_case(const std::filesystem::path& cases_file,
                              const std::filesystem::path& root, const std::string& id,
                              const std::filesystem::path& out, const CaseBenchOptions& options,
                              const std::function<void(int, const std::string&)>& log = {});

//! bench.json's summary of case scores (means; contact over grounded and airborne apart).
nlohmann::json bench_summary(const nlohmann::json& cases);

//! {"cases": sorted by id, "summary": bench_summary + settings}.
nlohmann::json bench_document(nlohmann::json cases, const nlohmann::json& settings,
                              double wall_seconds);

//! bench.md: the paper-style rows (Initial and this run) and the per-case table.
std::string bench_markdown(const nlohmann::json& bench);

//! One table from several runs (bench.json documents of different ablations): rows Initial
//! (of the first), then each run in the paper's order (single-view only, one view per round,
//! without rotation penalty, without SDF, full).
std::string bench_table_markdown(const std::vector<nlohmann::json>& benches);

//! Shards of one benchmark joined: cases of all (InvalidInput for different settings or a
//! case in two shards), summary recomputed, wall seconds the largest shard's.
nlohmann::json merge_benches(const std::vector<nlohmann::json>& benches);

}  // namespace a3syn
