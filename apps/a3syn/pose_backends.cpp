#include "pose_backends.h"

#include "a3syn/backends/backend_factory.h"
#include "a3syn/backends/torch_backends.h"
#include "a3syn/core/errors.h"
#include "a3syn/corr/classical_features.h"
#include "a3syn/pipeline/clip_source.h"
#include "a3syn/pipeline/feature_correspondence.h"
#include "a3syn/pipeline/images_source.h"
#include "a3syn/pipeline/inpainter_source.h"
#include "a3syn/pipeline/oracle_source.h"
#include "cli_util.h"

namespace a3syn::cli {
namespace {

// Model backends answer through the record/replay cache, so a rerun replays without a server.
std::unique_ptr<Inpainter> make_model_inpainter(const std::string& name,
                                                const BackendConfig& config,
                                                const std::filesystem::path& cache) {
  return with_cache(make_inpainter(name, config), cache);
}

std::unique_ptr<Verifier> make_model_verifier(const std::string& name, const BackendConfig& config,
                                              const std::filesystem::path& cache) {
  if (name == "none") return nullptr;
  return with_cache(make_verifier(name, config), cache);
}

// The correspondence's name and, for feature matches, every matcher option.
nlohmann::json correspondence_json(const BackendChoice& c) {
  nlohmann::json j = {{"name", c.correspondence}};
  if (c.correspondence == "ids") return j;
  const FeatureMatchOptions& m = c.matching;
  j["matching"] = {{"mutual", m.mutual},
                   {"mutual_radius", m.mutual_radius},
                   {"ratio", m.ratio},
                   {"ratio_radius", m.ratio_radius},
                   {"window", m.window},
                   {"temperature", m.temperature},
                   {"search_px", m.search_px},
                   {"search_centre", search_centre_name(m.search_centre)},
                   {"rematch_search_px", m.rematch_search_px},
                   {"rematch_shrink", m.rematch_shrink},
                   {"kinematic_px", m.kinematic_px},
                   {"kinematic_inlier_px", m.kinematic_inlier_px}};
  return j;
}

}  // namespace

std::unique_ptr<FeatureExtractor> torchscript_extractor(const BackendConfig& c) {
  if (c.feature_model.empty())
    throw InvalidInput(
        "--correspondence torchscript needs --feature-model FILE (a TorchScript DINOv2; "
        "docs/features.md shows how to export one)");
  TorchFeatureOptions o;
  o.image_size = c.feature_image_size;
  o.patch = c.feature_patch;
  o.upsample = c.feature_upsample;
  o.device = c.torch_device;
  return make_torchscript_extractor(c.feature_model, o);
}

PoseServices make_pose_services(const BackendChoice& c, const PreparedScene& job,
                                const std::string& prompt, const std::optional<CaseTarget>& target,
                                int supersample) {
  PoseServices s;
  if (c.proposals == "clip") {
    ClipSourceOptions o;
    o.supersample = supersample;
    s.source = std::make_unique<ClipProposalSource>(*job.asset, *job.scene, job.sdf, job.placement,
                                                    prompt, o);
  } else if (c.proposals == "oracle") {
    if (!target)
      throw InvalidInput(
          "--proposals oracle renders a case's target: it needs --case, --root and --id");
    s.source = std::make_unique<OracleProposalSource>(*job.asset, *job.scene, *target, supersample);
  } else if (c.proposals == "images") {
    s.source = std::make_unique<ImagesProposalSource>(c.images_dir);
  } else {
    s.inpainter = make_model_inpainter(c.proposals, c.config, c.config.cache_dir);
    s.source = std::make_unique<InpainterProposalSource>(*s.inpainter);
  }
  s.verifier = make_model_verifier(c.verifier, c.config, c.config.cache_dir);
  if (c.correspondence == "ids")
    s.correspondence = std::make_unique<IdsCorrespondence>();
  else if (c.correspondence == "classical")
    s.correspondence = std::make_unique<FeatureCorrespondence>(
        std::make_unique<ClassicalFeatureExtractor>(), c.matching);
  else if (c.correspondence == "torchscript")
    s.correspondence =
        std::make_unique<FeatureCorrespondence>(torchscript_extractor(c.config), c.matching);
  else
    throw InvalidInput("--correspondence " + c.correspondence +
                       ": unknown (ids, classical or torchscript)");
  if (!c.config.clip_model.empty()) {
    if (c.config.clip_vocab.empty())
      throw InvalidInput(
          "--clip-model needs --clip-vocab FILE: CLIP's bpe_simple_vocab_16e6.txt.gz");
    ClipScorerOptions co;
    co.device = c.config.torch_device;
    s.clip = make_clip_scorer(c.config.clip_model, c.config.clip_vocab, co);
  }
  s.description = {{"proposals", {{"name", c.proposals}, {"settings", s.source->settings()}}},
                   {"verifier",
                    {{"name", c.verifier},
                     {"settings", s.verifier ? s.verifier->describe() : "accepts every proposal"}}},
                   {"correspondence", correspondence_json(c)},
                   {"clip_score", s.clip ? s.clip->describe() : "none (no --clip-model)"},
                   {"cache", c.config.cache_dir.string()}};
  return s;
}

void run_and_report(const JobRequest& req, const PipelineOptions& options,
                    const BackendChoice& choice, const std::optional<CaseTarget>& target) {
  PoseServices services;
  JobRequest with_viewer = req;
  with_viewer.report.three_dir = three_js_dir();
  const JobOutcome out = run_job(
      with_viewer, options,
      [&](const PreparedScene& job, const std::filesystem::path& cache) {
        BackendChoice c = choice;
        // The default cache lives in the run folder, which is renamed into place at the end:
        // result.json names where it will be, not the temporary folder.
        const bool in_run = c.config.cache_dir.empty();
        if (in_run) c.config.cache_dir = cache;
        services = make_pose_services(c, job, req.description.prompt, target, options.supersample);
        if (in_run) services.description["cache"] = "cache (in the output folder)";
        return PipelineServices{services.source.get(),
                                services.correspondence.get(),
                                services.verifier.get(),
                                nullptr,
                                {},
                                services.description,
                                services.clip.get()};
      },
      [](int level, const std::string& line) { (level == 0 ? info : detail)(line); });
  const PhysicalMetrics& m = out.result.metrics;
  info("non-collision " + std::to_string(m.non_collision) + ", contact " +
       std::to_string(m.contact));
  if (!out.result.problems.empty()) {
    // Written whole (result.json says "failed" and why), so the run can be looked at; the
    // exit status says it is not a result.
    std::string why;
    for (const std::string& p : out.result.problems) why += (why.empty() ? "" : "; ") + p;
    throw SolverError("the run failed: " + why + " (written to " + out.out.string() +
                      "; look at the views' correspondences in " + out.report.string() + ")");
  }
  if (!common_flags().quiet) std::printf("%s\n", out.report.string().c_str());
}

}  // namespace a3syn::cli
