#include "a3syn/pipeline/pipeline_presets.h"

namespace a3syn {

void apply_preset(Preset preset, PipelineOptions& o) {
  o.preset = preset;
  o.correspondence = correspondence_options(preset);
  o.stage2.keep_ratio = view_filter_options(preset).keep_ratio;
  o.stage1.fixed_depth = stage1_fixed_depth(preset);
  o.contact.rule = preset == Preset::paper ? ContactPull::always : ContactPull::touching;
  // The guards against wrong matches (docs/presets.md, "features"); off in the other two.
  const PipelineOptions d;
  const bool f = preset == Preset::features;
  o.trim.factor = f ? 3.0 : d.trim.factor;
  o.refuse_ratio = f ? 2.0 : d.refuse_ratio;
  o.stage1.rematch = f ? 4 : d.stage1.rematch;
  o.stage2.rematch = f ? 2 : d.stage2.rematch;
  o.stage2.epsilon = f ? 3000.0 : d.stage2.epsilon;
}

PipelineOptions pipeline_options(Preset preset) {
  PipelineOptions o;
  apply_preset(preset, o);
  return o;
}

}  // namespace a3syn
