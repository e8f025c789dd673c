// a3syn bench cases: the pipeline on every case of a cases file, scored against the targets
// (docs/benchmark.md); a3syn bench merge joins shards; a3syn bench table puts runs side by side.
//   a3syn bench cases FILE.json --root DIR [-o OUT] [--ids ID,...]
//     [--preset paper|robust|features] [--ablation none|no-rp|no-mv|sv-only|no-sdf]
//     [--outliers F] [--jitter PX] [--swap-limbs F] [--mirror-views F]
//     [--features ids|classical] [--relight] [--jobs N] [--shard I/N] [--seeds S,S,...]
#include <atomic>
#include <chrono>
#include <exception>
#include <memory>
#include <mutex>
#include <thread>

#include "a3syn/bench/case_bench.h"
#include "a3syn/bench/seed_runs.h"
#include "a3syn/core/errors.h"
#include "a3syn/core/file_io.h"
#include "a3syn/core/format.h"
#include "a3syn/core/output_batch.h"
#include "backend_options.h"
#include "cli_util.h"
#include "matching_flags.h"
#include "pose_backends.h"
#include "pose_options.h"

namespace a3syn::cli {
namespace {

struct CasesArgs {
  std::filesystem::path cases, root, out = "bench-cases";
  std::vector<std::string> ids;
  std::string ablation = "none", features = "ids", shard;
  MatchingFlags matching;  //!< resolved against the preset into options.matching
  int jobs = 1;
  std::vector<std::uint64_t> seeds;  //!< --seeds: one run per base seed, OUT/seed-S/
  bool no_sheet = false;
  CaseBenchOptions options;
  BackendConfig torch;  //!< --features torchscript: --feature-model and its input options
  //! The re-match extractor's departures from the first match's classical options.
  std::vector<double> rematch_scales;
  bool rematch_log_chroma = false, rematch_chroma_gradients = false;
  double rematch_lightness_weight = -1;  // -1: the first match's
};

// --classical-rematch-*: the re-match calls get their own classical extractor, the first
// match's options with the ones given changed.
void rematch_extractor(CasesArgs& a) {
  if (a.rematch_scales.empty() && !a.rematch_log_chroma && !a.rematch_chroma_gradients &&
      a.rematch_lightness_weight < 0)
    return;
  ClassicalFeatureOptions o = a.options.classical;
  if (!a.rematch_scales.empty()) o.scales = a.rematch_scales;
  o.log_chroma = o.log_chroma || a.rematch_log_chroma;
  o.chroma_gradients = o.chroma_gradients || a.rematch_chroma_gradients;
  if (a.rematch_lightness_weight >= 0) o.lightness_weight = a.rematch_lightness_weight;
  a.options.rematch_classical = o;
}

// --features torchscript: the model loads once here, so a bad file fails before any case runs,
// and then once per case (each case its own module: cases run in parallel).
void learned_extractor(CasesArgs& a) {
  if (a.options.features != CaseFeatures::torchscript) return;
  if (a.torch.feature_model.empty()) return;  // check_bench_options says what is missing
  torchscript_extractor(a.torch);
  const BackendConfig c = a.torch;
  a.options.make_extractor = [c] { return torchscript_extractor(c); };
  a.options.feature_model = format("%s (image %d, patch %d, upsample %d)",
                                   std::filesystem::absolute(c.feature_model).string().c_str(),
                                   c.feature_image_size, c.feature_patch, c.feature_upsample);
}

// bench.json and bench.md, both or neither.
void write_bench(const std::filesystem::path& out, const nlohmann::json& bench) {
  OutputBatch outputs;
  write_json_file(out / "bench.json", bench);
  write_file_atomic(out / "bench.md", bench_markdown(bench));
  outputs.commit();
}

// The cases to run: all of the file's, or --ids (each checked), then this --shard's slice.
std::vector<std::string> selected_ids(const CasesArgs& a) {
  std::vector<std::string> ids = case_ids(a.cases);
  if (!a.ids.empty()) {
    for (const std::string& id : a.ids)
      if (std::find(ids.begin(), ids.end(), id) == ids.end())
        throw InvalidInput("--ids: no case '" + id + "' in " + a.cases.string());
    ids = a.ids;
  }
  if (a.shard.empty()) return ids;
  const std::size_t slash = a.shard.find('/');
  int i = 0, n = 0;
  try {
    if (slash == std::string::npos) throw std::invalid_argument("no slash");
    i = std::stoi(a.shard.substr(0, slash));
    n = std::stoi(a.shard.substr(slash + 1));
  } catch (const std::exception&) {
    throw InvalidInput("--shard " + a.shard + ": expected I/N, e.g. 1/4");
  }
  if (n < 1 || i < 1 || i > n) throw InvalidInput("--shard " + a.shard + ": I/N needs 1 <= I <= N");
  return shard_ids(ids, i, n);
}

// Every case's score, or the exception it failed with, in the order of ids.
struct CaseRuns {
  std::vector<nlohmann::json> scores;
  std::vector<std::exception_ptr> failed;
};

// --jobs workers take the next case until none is left; log lines do not interleave.
CaseRuns run_all_cases(const CasesArgs& a, const std::vector<std::string>& ids) {
  std::mutex mu;
  CaseRuns runs{std::vector<nlohmann::json>(ids.size()),
                std::vector<std::exception_ptr>(ids.size())};
  std::atomic<std::size_t> next{0};
  const auto log = [&](int level, const std::string& line) {
    std::lock_guard<std::mutex> lock(mu);
    (level == 0 ? info : detail)(line);
  };
  const auto worker = [&] {
    for (std::size_t k; (k = next++) < ids.size();) {
      try {
        runs.scores[k] = run_bench_case(a.cases, a.root, ids[k], a.out, a.options, log);
      } catch (const std::exception& e) {
        runs.failed[k] = std::current_exception();
        log(0, ids[k] + ": failed: " + e.what());
      }
    }
  };
  std::vector<std::thread> pool;
  for (int j = 1; j < std::min<int>(a.jobs, static_cast<int>(ids.size())); ++j)
    pool.emplace_back(worker);
  worker();
  for (std::thread& t : pool) t.join();
  return runs;
}

void print_summary(const nlohmann::json& bench, double wall) {
  const nlohmann::json& s = bench["summary"];
  info(
      format("joint error %.2f%% (median %.2f%%, worst %.2f%%), non-collision %.4f, contact "
             "%.2f grounded / %.2f airborne, wall %.1f s",
             s["joint_error_pct"].get<double>(), s["joint_error_pct_median"].get<double>(),
             s["joint_error_pct_max"].get<double>(), s["non_collision"].get<double>(),
             s["contact_grounded"].get<double>(), s["contact_airborne"].get<double>(), wall));
}

// The options the flags name, checked before anything runs.
void prepare_cases(CasesArgs& a) {
  if (a.root.empty())
    throw InvalidInput("bench cases needs --root (the folder case paths are relative to)");
  if (a.jobs < 1) throw InvalidInput("--jobs must be at least 1");
  a.options.ablation = ablation_from_name(a.ablation);
  a.options.features = case_features_from_name(a.features);
  a.options.matching = matching_options(a.matching, a.options.pipeline.preset);
  learned_extractor(a);
  rematch_extractor(a);
  check_bench_options(a.options);
  a.options.contact_sheet = !a.no_sheet;
}

// One run of the selected cases into a.out; its bench.json. A failed case is rethrown after
// the others' bench.json is written.
nlohmann::json run_once(const CasesArgs& a) {
  const std::vector<std::string> ids = selected_ids(a);
  check_outputs({{"-o", a.out, {}}}, {a.cases});
  std::filesystem::create_directories(a.out);
  info("bench cases: " + std::to_string(ids.size()) + " cases, " + std::to_string(a.jobs) +
       " at a time, into " + a.out.string());
  const auto t0 = std::chrono::steady_clock::now();
  const CaseRuns runs = run_all_cases(a, ids);
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  nlohmann::json cases = nlohmann::json::array();
  std::exception_ptr first;
  int failures = 0;
  for (std::size_t k = 0; k < ids.size(); ++k) {
    if (runs.failed[k]) {
      ++failures;
      if (!first) first = runs.failed[k];
    } else {
      cases.push_back(runs.scores[k]);
    }
  }
  nlohmann::json bench = bench_document(cases, bench_settings(a.options), wall);
  write_bench(a.out, bench);
  print_summary(bench, wall);
  if (!common_flags().quiet) std::printf("%s\n", (a.out / "bench.md").string().c_str());
  if (first) {
    info(std::to_string(failures) + " of " + std::to_string(ids.size()) +
         " cases failed; bench.json holds the others");
    std::rethrow_exception(first);
  }
  return bench;
}

void run_cases(CasesArgs& a) {
  prepare_cases(a);
  if (a.seeds.empty()) {
    run_once(a);
    return;
  }
  // Every seed's run in its own folder (each resumes as a single run does), then the summary.
  selected_ids(a);  // a bad --ids or --shard fails before any run
  check_outputs({{"-o", a.out, {}}}, {a.cases});
  std::vector<nlohmann::json> benches;
  // A seed whose run has a failed case still writes its bench.json, and the later seeds run:
  // one failure does not cost the rest of a long run. The summary needs every case of every
  // seed, so then there is none.
  std::exception_ptr first;
  std::vector<std::string> failed;
  for (const std::uint64_t seed : a.seeds) {
    CasesArgs one = a;
    one.options.pipeline.seed = seed;
    one.out = a.out / ("seed-" + std::to_string(seed));
    info("bench cases: seed " + std::to_string(seed));
    try {
      benches.push_back(run_once(one));
    } catch (const std::exception&) {
      if (!first) first = std::current_exception();
      failed.push_back(std::to_string(seed));
    }
  }
  if (first) {
    std::string list = failed[0];
    for (std::size_t k = 1; k < failed.size(); ++k) list += ", " + failed[k];
    info(std::string(failed.size() == 1 ? "a case failed at seed " : "cases failed at seeds ") +
         list +
         "; no seeds.json (it needs every case at every seed); the seed-S folders "
         "hold the runs");
    std::rethrow_exception(first);
  }
  const nlohmann::json doc = seeds_document(a.seeds, benches);
  OutputBatch outputs;
  write_json_file(a.out / "seeds.json", doc);
  write_file_atomic(a.out / "seeds.md", seeds_markdown(doc));
  outputs.commit();
  const nlohmann::json& s = doc["summary"];
  info(format("over %d seeds: joint error %.2f%% (lowest %.2f%%, highest %.2f%%)",
              s["seeds"].get<int>(), s["joint_error_pct_mean"].get<double>(),
              s["joint_error_pct_lowest"].get<double>(),
              s["joint_error_pct_highest"].get<double>()));
  if (!common_flags().quiet) std::printf("%s\n", (a.out / "seeds.md").string().c_str());
}

struct MergeArgs {
  std::vector<std::filesystem::path> inputs;
  std::filesystem::path out;
};

void run_merge(const MergeArgs& a) {
  std::vector<nlohmann::json> benches;
  for (const std::filesystem::path& in : a.inputs)
    benches.push_back(read_json_file(in / "bench.json"));
  const nlohmann::json merged = merge_benches(benches);
  std::filesystem::create_directories(a.out);
  // The per-case folders come along, so the merged output reads like one run's.
  for (const std::filesystem::path& in : a.inputs)
    for (const nlohmann::json& c : read_json_file(in / "bench.json")["cases"]) {
      const std::string id = c["id"].get<std::string>();
      const std::filesystem::path from = in / id, to = a.out / id;
      if (std::filesystem::exists(from) && !std::filesystem::exists(to) &&
          std::filesystem::weakly_canonical(from) != std::filesystem::weakly_canonical(to))
        std::filesystem::copy(from, to, std::filesystem::copy_options::recursive);
    }
  write_bench(a.out, merged);
  info("merged " + std::to_string(merged["cases"].size()) + " cases from " +
       std::to_string(a.inputs.size()) + " outputs");
  if (!common_flags().quiet) std::printf("%s\n", (a.out / "bench.md").string().c_str());
}

struct TableArgs {
  std::vector<std::filesystem::path> inputs;
  std::filesystem::path out;
};

void run_table(const TableArgs& a) {
  std::vector<nlohmann::json> benches;
  for (const std::filesystem::path& in : a.inputs)
    benches.push_back(read_json_file(in / "bench.json"));
  const std::string md = bench_table_markdown(benches);
  if (a.out.empty())
    std::printf("%s", md.c_str());
  else
    write_file_atomic(a.out, md);
}

void register_bench_merge(CLI::App& bench) {
  auto m = std::make_shared<MergeArgs>();
  CLI::App* merge = bench.add_subcommand(
      "merge", "join the outputs of `bench cases` shards (same settings) into one");
  merge->add_option("inputs", m->inputs, "output directories of the shards")->required();
  merge->add_option("-o,--output", m->out, "merged output directory")->required();
  merge->callback([m] { run_merge(*m); });
}

void register_bench_table(CLI::App& bench) {
  auto t = std::make_shared<TableArgs>();
  CLI::App* table = bench.add_subcommand(
      "table",
      "one paper-style table (Initial, single-view only, without rotation penalty, without "
      "SDF, full) from several `bench cases` outputs");
  table->add_option("inputs", t->inputs, "output directories of the runs")->required();
  table->add_option("-o,--output", t->out, "write the table here (default: standard output)");
  table->callback([t] { run_table(*t); });
}

}  // namespace

void register_bench_cases(CLI::App& bench) {
  auto a = std::make_shared<CasesArgs>();
  CLI::App* cmd = bench.add_subcommand(
      "cases",
      "the whole pipeline on every case of a cases file with the oracle proposal source and "
      "exact (optionally corrupted) or feature correspondences, scored against the targets; "
      "writes OUT/bench.json, OUT/bench.md and OUT/<id>/ (docs/benchmark.md)");
  cmd->add_option("cases", a->cases, "cases file (a3syn-cases/1)")->required();
  cmd->add_option("--root", a->root, "folder the case paths are relative to")->required();
  cmd->add_option("-o,--output", a->out, "output directory")->capture_default_str();
  cmd->add_option("--ids", a->ids, "only these cases")->delimiter(',');
  cmd->add_option("--ablation", a->ablation,
                  "none (full method), no-rp (lambda_RP = 0), no-mv (one view per stage-2 "
                  "round), sv-only (stage 1 only), no-sdf (no SDF loss, no settling)")
      ->check(CLI::IsMember({"none", "no-rp", "no-mv", "sv-only", "no-sdf"}))
      ->capture_default_str();
  cmd->add_option("--outliers", a->options.corruption.outliers,
                  "fraction of matches moved to random object pixels")
      ->check(finite_in(0, 1))
      ->capture_default_str();
  cmd->add_option("--jitter", a->options.corruption.jitter_px,
                  "Gaussian pixel noise (sigma, pixels) on every match")
      ->check(finite_in(0, 1e4))
      ->capture_default_str();
  cmd->add_option("--swap-limbs", a->options.corruption.swap_limbs,
                  "per view, probability of each left/right bone pair being swapped")
      ->check(finite_in(0, 1))
      ->capture_default_str();
  cmd->add_option("--mirror-views", a->options.corruption.mirror_views,
                  "probability of each stage-2 proposal view being mirrored head-to-tail")
      ->check(finite_in(0, 1))
      ->capture_default_str();
  cmd->add_option("--corruption-seed", a->options.corruption.seed,
                  "seed of the corruptions and of --relight (mixed with each case id)")
      ->capture_default_str();
  cmd->add_option("--features", a->features,
                  "ids (exact: every vertex's pixel in the oracle's render), classical (the "
                  "weight-free feature matcher on the images; refuses the match corruptions) "
                  "or torchscript (the same matcher on --feature-model's maps)")
      ->check(CLI::IsMember({"ids", "classical", "torchscript"}))
      ->capture_default_str();
  add_feature_model_options(*cmd, a->torch);
  cmd->add_flag("--relight", a->options.relight,
                "the oracle renders each proposal view under its own light direction and "
                "intensity, background colour and object tint (docs/benchmark.md)");
  cmd->add_flag(
      "--audit-matches", a->options.audit_matches,
      "with --features classical or torchscript: compare every view's per-bone targets with the "
      "exact ones into OUT/<id>/match_audit.json (the solve is unchanged)");
  cmd->add_flag("--classical-unsigned{false}", a->options.classical.signed_orientation,
                "classical features: gradient directions modulo 180 degrees (docs/features.md)");
  cmd->add_option("--classical-background", a->options.classical.background_delta_e,
                  "classical features: background suppression, a CIE Lab distance to the "
                  "colours on the region's border (0 = off; docs/features.md)")
      ->check(CLI::NonNegativeNumber)
      ->capture_default_str();
  cmd->add_flag("--classical-log-chroma", a->options.classical.log_chroma,
                "classical features: lightness and log-chromaticity instead of CIE Lab (shading "
                "invariant colour; docs/features.md)");
  cmd->add_flag("--classical-chroma-gradients", a->options.classical.chroma_gradients,
                "classical features: orientation histograms of the two chroma channels too");
  cmd->add_option("--classical-lightness-weight", a->options.classical.lightness_weight,
                  "classical features: weight of lightness and its orientation histogram")
      ->check(CLI::NonNegativeNumber)
      ->capture_default_str();
  cmd->add_option("--classical-rematch-scales", a->rematch_scales,
                  "classical features: box scales (fractions of the image side) of the guided "
                  "re-match calls' own extractor (default: the first match's)")
      ->delimiter(',')
      ->check(CLI::PositiveNumber);
  cmd->add_flag("--classical-rematch-log-chroma", a->rematch_log_chroma,
                "classical features: the re-match calls' extractor uses log-chromaticity");
  cmd->add_flag("--classical-rematch-chroma-gradients", a->rematch_chroma_gradients,
                "classical features: the re-match calls' extractor has chroma histograms");
  cmd->add_option("--classical-rematch-lightness-weight", a->rematch_lightness_weight,
                  "classical features: the re-match calls' lightness weight")
      ->check(CLI::NonNegativeNumber);
  add_matching_flags(*cmd, a->matching);
  // Bound before add_pipeline_options below sets the struct's values: the member stays put.
  cmd->add_option("--stage2-guided-from", a->options.pipeline.stage2.guided_from_round,
                  "stage 2: rounds from this one on (1-based) match their first proposal with "
                  "the re-match blocks' guided search (--match-rematch-search-px); 0 = never")
      ->check(CLI::NonNegativeNumber)
      ->capture_default_str();
  cmd->add_option("--jobs", a->jobs, "cases run in parallel")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  cmd->add_option("--shard", a->shard, "run only slice I of N (1-based), e.g. 2/4");
  cmd->add_option("--oracle-supersample", a->options.oracle_supersample,
                  "supersampling of the oracle's renders")
      ->check(CLI::Range(1, 8))
      ->capture_default_str();
  cmd->add_flag("--no-contact-sheet", a->no_sheet, "skip OUT/<id>/contact_sheet.png");
  a->options.pipeline = pipeline_options();
  add_pipeline_options(*cmd, a->options.pipeline);
  cmd->add_option("--seeds", a->seeds,
                  "one run per base seed (instead of --seed), each into OUT/seed-S/, and "
                  "OUT/seeds.json and seeds.md with the mean over them: one run of classical "
                  "features moves by a point or two with the seed (docs/benchmark.md)")
      ->delimiter(',')
      ->excludes(cmd->get_option("--seed"));
  cmd->callback([a] { run_cases(*a); });

  register_bench_merge(bench);
  register_bench_table(bench);
}

}  // namespace a3syn::cli
