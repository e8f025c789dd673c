#pragma once
// One whole run as the command line starts it: the output directory (all or nothing, with
// resume), the scene SDF, the services, both stages, the outputs, the final rename.
#include <filesystem>
#include <functional>

#include "a3syn/pipeline/outputs.h"
#include "a3syn/pipeline/run_directory.h"

namespace a3syn {

struct JobRequest {
  const RiggedAsset* asset = nullptr;
  const TriangleMesh* scene = nullptr;
  Similarity placement;
  JobDescription description;  //!< prompt, paths, placement, backends for result.json
  std::filesystem::path out;
  //! Identifies the inputs beyond the options (file hashes, backend names): a saved stage is
  //! resumed only under the same key.
  std::string key;
  ReportOptions report;  //!< where the report's 3D viewer gets three.js
  //! Insist on going on with an interrupted run of the same inputs (--resume): InvalidInput
  //! when there is none, instead of starting over.
  bool resume = false;
};

struct JobOutcome {
  std::filesystem::path out;
  std::filesystem::path report;
  PipelineResult result;
  int resumed_stages = 0;
};

//! Builds the services once the scene is prepared (the clip source needs its SDF). The
//! callee owns what the pointers point to; cache_dir is where backends record and replay.
using ServicesFactory = std::function<PipelineServices(const PreparedScene& job,
                                                       const std::filesystem::path& cache_dir)>;

//! A source waiting for images made outside (ProposalsPending) leaves the run folder with its
//! views and finished stages, plus WAITING.txt listing the files awaited; the exception goes on
//! to the caller with that file's path in its message.
JobOutcome run_job(const JobRequest& request, const PipelineOptions& options,
                   const ServicesFactory& make_services,
                   const std::function<void(int, const std::string&)>& log = {});

}  // namespace a3syn
