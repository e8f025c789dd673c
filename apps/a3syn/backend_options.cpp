#include "backend_options.h"

#include <string>

namespace a3syn::cli {

namespace {

template <typename T, typename Set>
void option(CLI::App& command, const std::string& name, const std::string& help, Set&& set) {
  command.add_option_function<T>(name, std::forward<Set>(set), help)->group("Model backends");
}

}  // namespace

void add_feature_model_options(CLI::App& command, BackendConfig& config) {
  BackendConfig* c = &config;
  option<std::string>(command, "--feature-model",
                      "TorchScript feature extractor for the torchscript correspondences (DINOv2 "
                      "ViT-B/14; docs/features.md)",
                      [c](const std::string& v) { c->feature_model = v; });
  const auto positive = [](const char* flag, int& field) {
    return [flag, &field](int v) {
      if (v < 1) throw CLI::ValidationError(flag, "must be at least 1");
      field = v;
    };
  };
  option<int>(command, "--feature-image-size", "the feature model's square input side (518)",
              positive("--feature-image-size", c->feature_image_size));
  option<int>(command, "--feature-patch", "the feature model's patch size in pixels (14)",
              positive("--feature-patch", c->feature_patch));
  option<int>(command, "--feature-upsample", "patch grid upsampled by this factor (1)",
              positive("--feature-upsample", c->feature_upsample));
  option<std::string>(command, "--torch-device", "auto (CUDA when there), cpu or cuda",
                      [c](const std::string& v) { c->torch_device = v; });
}

void add_backend_options(CLI::App& command, BackendConfig& config) {
  BackendConfig* c = &config;
  // Read while parsing, before the other options' values are stored, so they override it.
  command
      .add_option_function<std::string>(
          "--config", [c](const std::string& file) { *c = read_backend_config(file, *c); },
          "JSON file of backend settings (docs/backends.md); flags override it")
      ->trigger_on_parse()
      ->group("Model backends");
  option<std::string>(command, "--comfyui-url", "ComfyUI server, e.g. http://127.0.0.1:8188",
                      [c](const std::string& v) { c->comfyui_url = v; });
  option<std::string>(command, "--comfyui-graph-stage1",
                      "API-format graph with placeholders for stage 1 (default: built-in Flux "
                      "ControlNet inpainting)",
                      [c](const std::string& v) { c->comfyui_graph_stage1 = v; });
  option<std::string>(command, "--comfyui-graph-stage2",
                      "API-format graph for stage 2's partial denoising (default: built-in)",
                      [c](const std::string& v) { c->comfyui_graph_stage2 = v; });
  option<std::string>(
      command, "--sdapi-url",
      "AUTOMATIC1111 / Forge / stable-diffusion.cpp server, e.g. http://127.0.0.1:7860",
      [c](const std::string& v) { c->sdapi_url = v; });
  option<std::string>(command, "--verifier-url",
                      "OpenAI-compatible chat server (base URL or full .../chat/completions)",
                      [c](const std::string& v) { c->verifier_url = v; });
  option<std::string>(command, "--verifier-model",
                      "model name for the openai verifier (default gpt-4o)",
                      [c](const std::string& v) { c->verifier_model = v; });
  option<std::string>(command, "--verifier-key-env",
                      "environment variable holding the API key (default OPENAI_API_KEY)",
                      [c](const std::string& v) { c->verifier_key_env = v; });
  option<double>(command, "--backend-timeout",
                 "seconds to wait for each request and image (default 300)", [c](double v) {
                   if (!(v > 0))
                     throw CLI::ValidationError("--backend-timeout", "must be positive");
                   c->timeout_s = v;
                 });
  option<int>(command, "--backend-retries", "extra tries on connection errors (default 2)",
              [c](int v) {
                if (v < 0) throw CLI::ValidationError("--backend-retries", "must be 0 or more");
                c->retries = v;
              });
  option<std::string>(command, "--cache", "record/replay directory for backend answers",
                      [c](const std::string& v) { c->cache_dir = v; });
  add_feature_model_options(command, config);
  option<std::string>(command, "--clip-model",
                      "TorchScript CLIP (encode_image, encode_text): the CLIP score of the "
                      "result (docs/features.md)",
                      [c](const std::string& v) { c->clip_model = v; });
  option<std::string>(command, "--clip-vocab",
                      "CLIP's merges file bpe_simple_vocab_16e6.txt(.gz), for --clip-model",
                      [c](const std::string& v) { c->clip_vocab = v; });
}

}  // namespace a3syn::cli
