#pragma once
// Pipeline options for tests: small images and a coarse SDF, so a whole run takes a second.
#include "a3syn/pipeline/pipeline.h"

namespace a3syn::test {

inline PipelineOptions small_pipeline_options() {
  PipelineOptions o;
  o.image_size = 128;
  o.supersample = 1;
  o.sdf.resolution = 48;
  return o;
}

}  // namespace a3syn::test
