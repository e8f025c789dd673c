#pragma once
// The paper's CLIP score of a result (DESIGN.md 5: cosine of CLIP ViT-B/32 image and prompt
// embeddings, mean over views), from a ClipScorer the command line hands in.
#include <nlohmann/json.hpp>
#include <string>

#include "a3syn/pipeline/model_backends.h"
#include "a3syn/pipeline/pipeline.h"

namespace a3syn {

//! The solved pose in the scene, rendered from the views the method itself used (stage 1's and
//! the last stage-2 round's, read from result.stages), scored against the prompt:
//! {"scorer", "views": [{"stage", "azimuth_deg", "elevation_deg", "score"}], "mean"}.
nlohmann::json clip_score(ClipScorer& scorer, const PipelineResult& result,
                          const PreparedScene& job, const std::string& prompt,
                          const PipelineOptions& options);

}  // namespace a3syn
