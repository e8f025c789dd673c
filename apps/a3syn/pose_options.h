#pragma once
// The pipeline's numbers as flags, one per option field, and --preset (pipeline_presets.h).
#include <CLI/CLI.hpp>

#include "a3syn/pipeline/pipeline_presets.h"

namespace a3syn::cli {

//! o's values are the defaults --help shows; commands start it from pipeline_options() (the
//! default preset).
void add_pipeline_options(CLI::App& cmd, PipelineOptions& o);

}  // namespace a3syn::cli
