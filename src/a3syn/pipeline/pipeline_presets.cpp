#include "a3syn/pipeline/pipeline_presets.h"

namespace a3syn {

void apply_preset(Preset preset, PipelineOptions& o) {
  o.preset = preset;
  o.correspondence = correspondence_options(preset);
  o.stage2.keep_ratio = view_filter_options(preset).keep_ratio;
  o.stage1.fixed_depth = stage1_fixed_depth(preset);
  o.contact.rule = preset == Preset::robust ? ContactPull::touching : ContactPull::always;
  // Bone trimming above 64 px and refusing a stage above 2 epsilon: exact matches trim and
  // refuse nothing (1.16% either way), classical relit matches 19.14% -> 12.90%
  // (docs/benchmark.md, branch relight3). The paper takes every bone and every fit.
  const BoneTrimOptions paper_trim;
  o.trim.factor = preset == Preset::robust ? 3.0 : paper_trim.factor;
  o.trim.min_residual = preset == Preset::robust ? 64.0 : paper_trim.min_residual;
  o.refuse_ratio = preset == Preset::robust ? 2.0 : PipelineOptions{}.refuse_ratio;
}

PipelineOptions pipeline_options(Preset preset) {
  PipelineOptions o;
  apply_preset(preset, o);
  return o;
}

}  // namespace a3syn
