#pragma once
// The model-backend flags every command that talks to a model server shares, mapped one-to-one
// onto BackendConfig. --config FILE is read first, wherever it stands on the line, so flags
// override the file.
#include <CLI/CLI.hpp>

#include "a3syn/backends/backend_config.h"

namespace a3syn::cli {

//! Registers --config, --comfyui-url, --comfyui-graph-stage1/-stage2, --sdapi-url,
//! --verifier-url, --verifier-model, --verifier-key-env, --backend-timeout,
//! --backend-retries and --cache on `command`; values land in `config`, which must outlive
//! the parse.
void add_backend_options(CLI::App& command, BackendConfig& config);

//! The learned extractor's flags alone (add_backend_options registers them too):
//! --feature-model, --feature-image-size, --feature-patch, --feature-upsample, --torch-device.
void add_feature_model_options(CLI::App& command, BackendConfig& config);

}  // namespace a3syn::cli
