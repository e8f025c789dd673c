#pragma once
// The presets (optim/presets.h) at the pipeline's level: besides the fit's filters they set
// the contact rule and the guards, which only the pipeline has.
#include "a3syn/optim/presets.h"
#include "a3syn/pipeline/pipeline.h"

namespace a3syn {

//! Sets every field a preset governs (docs/presets.md's tables) to that preset's value, and
//! options.preset: the correspondence filter and verification, the view filter's rescue rule,
//! stage 1's depth, the contact rule (paper: always; robust, features: touching) and the
//! guards (features only: trimming, refusal, re-match blocks, epsilon 3000). Other fields are
//! left alone; the matcher's part of a preset is feature_match_options (optim/presets.h).
void apply_preset(Preset preset, PipelineOptions& options);

//! PipelineOptions{} (the paper's values) with apply_preset(preset).
PipelineOptions pipeline_options(Preset preset = default_preset);

}  // namespace a3syn
