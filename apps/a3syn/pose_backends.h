#pragma once
// The services `pose` and `demo` hand to the pipeline, made from the command line's names.
// Offline sources (clip, oracle) are built here; model backends (comfyui, sdapi inpainters;
// openai, ask verifiers) come from src/a3syn/backends/backend_factory.h, wrapped in its
// record/replay cache.
#include <filesystem>
#include <memory>
#include <optional>
#include <string>

#include "a3syn/backends/backend_config.h"
#include "a3syn/corr/feature_map.h"
#include "a3syn/corr/feature_matching.h"
#include "a3syn/pipeline/cases.h"
#include "a3syn/pipeline/job.h"
#include "a3syn/pipeline/pipeline.h"

namespace a3syn::cli {

struct BackendChoice {
  std::string proposals = "clip";    //!< clip, oracle, images, or a model backend
  std::filesystem::path images_dir;  //!< for `images`: the folder of the user's proposals
  std::string verifier = "none";
  std::string correspondence = "ids";  //!< ids, classical or torchscript
  FeatureMatchOptions matching;        //!< classical and torchscript's matcher
  //! Endpoints, time-outs and the record/replay directory (--cache; empty = inside the run
  //! directory), filled by add_backend_options.
  BackendConfig config;
};

struct PoseServices {
  std::unique_ptr<Inpainter> inpainter;
  std::unique_ptr<ProposalSource> source;
  std::unique_ptr<Verifier> verifier;
  std::unique_ptr<Correspondence> correspondence;
  std::unique_ptr<ClipScorer> clip;  //!< null without --clip-model
  nlohmann::json description;        //!< for result.json
};

//! The TorchScript extractor of config's --feature-model and input options; InvalidInput
//! without a model file (naming the flag), or as make_torchscript_extractor.
std::unique_ptr<FeatureExtractor> torchscript_extractor(const BackendConfig& config);

//! \param target the case's target, needed by (and only read for) `oracle`
PoseServices make_pose_services(const BackendChoice& choice, const PreparedScene& job,
                                const std::string& prompt, const std::optional<CaseTarget>& target,
                                int supersample);

//! Runs the job with these services, prints progress per stage (honouring -q/-v), the
//! metrics and, last on stdout, the path of report.html.
void run_and_report(const JobRequest& request, const PipelineOptions& options,
                    const BackendChoice& choice, const std::optional<CaseTarget>& target);

}  // namespace a3syn::cli
