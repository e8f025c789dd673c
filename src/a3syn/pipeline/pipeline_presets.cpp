#include "a3syn/pipeline/pipeline_presets.h"

namespace a3syn {

void apply_preset(Preset preset, PipelineOptions& o) {
  o.preset = preset;
  o.correspondence = correspondence_options(preset);
  o.stage2.keep_ratio = view_filter_options(preset).keep_ratio;
  o.stage1.fixed_depth = stage1_fixed_depth(preset);
  o.contact.rule = preset == Preset::robust ? ContactPull::touching : ContactPull::always;
}

PipelineOptions pipeline_options(Preset preset) {
  PipelineOptions o;
  apply_preset(preset, o);
  return o;
}

}  // namespace a3syn
