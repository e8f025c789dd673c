#pragma once
// The presets (optim/presets.h) at the pipeline's level: besides the fit's filters they set
// the contact rule, which only the pipeline has.
#include "a3syn/optim/presets.h"
#include "a3syn/pipeline/pipeline.h"

namespace a3syn {

//! Sets every field a preset governs (docs/presets.md's table) to that preset's value, and
//! options.preset: the correspondence filter, the view filter's rescue rule, stage 1's depth
//! and the contact rule (paper: always; robust: touching). Other fields are left alone.
void apply_preset(Preset preset, PipelineOptions& options);

//! PipelineOptions{} (the paper's values) with apply_preset(preset).
PipelineOptions pipeline_options(Preset preset = default_preset);

}  // namespace a3syn
