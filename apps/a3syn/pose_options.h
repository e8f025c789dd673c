#pragma once
// The pipeline's numbers as flags, one per option field, defaults the paper's (DESIGN.md 5).
#include <CLI/CLI.hpp>

#include "a3syn/pipeline/pipeline.h"

namespace a3syn::cli {

void add_pipeline_options(CLI::App& cmd, PipelineOptions& o);

}  // namespace a3syn::cli
