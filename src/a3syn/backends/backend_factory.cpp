#include "a3syn/backends/backend_factory.h"

#include <unistd.h>

#include <iostream>

#include "a3syn/backends/ask_verifier.h"
#include "a3syn/backends/comfyui_inpainter.h"
#include "a3syn/backends/openai_verifier.h"
#include "a3syn/backends/request_cache.h"
#include "a3syn/backends/sdapi_inpainter.h"
#include "a3syn/core/errors.h"

namespace a3syn {

namespace {

class NoneVerifier : public Verifier {
 public:
  std::string describe() const override { return "none"; }
  Verdict verify(const Image&, const std::string&) override {
    return {true, "not verified (--verifier none)"};
  }
};

HttpOptions http_options(const BackendConfig& c) {
  if (!(c.timeout_s > 0)) throw InvalidInput("--backend-timeout must be positive");
  if (!(c.connect_timeout_s > 0)) throw InvalidInput("connect_timeout_s must be positive");
  if (c.retries < 0) throw InvalidInput("--backend-retries must be 0 or more");
  if (!(c.retry_delay_s >= 0)) throw InvalidInput("retry_delay_s must be 0 or more");
  return {c.timeout_s, c.connect_timeout_s, c.retries, c.retry_delay_s};
}

void require(const std::string& value, const std::string& backend, const std::string& flag,
             const std::string& key, const std::string& example) {
  if (value.empty())
    throw InvalidInput(backend + " needs a server: set " + flag + " (config key " + key +
                       "), e.g. " + example);
}

GraphTemplate graph(const std::filesystem::path& file, int stage) {
  return file.empty() ? builtin_graph(stage) : read_graph_template(file);
}

std::string joined(const std::vector<std::string>& names) {
  std::string s;
  for (const std::string& n : names) s += (s.empty() ? "" : ", ") + n;
  return s;
}

}  // namespace

std::vector<std::string> inpainter_names() { return {"comfyui", "sdapi"}; }
std::vector<std::string> verifier_names() { return {"openai", "ask", "none"}; }

std::unique_ptr<Inpainter> make_inpainter(const std::string& name, const BackendConfig& config) {
  if (name == "comfyui") {
    require(config.comfyui_url, "comfyui", "--comfyui-url", "comfyui.url", "http://127.0.0.1:8188");
    ComfyUiOptions o;
    o.url = config.comfyui_url;
    o.stage1 = graph(config.comfyui_graph_stage1, 1);
    o.stage2 = graph(config.comfyui_graph_stage2, 2);
    o.http = http_options(config);
    return std::make_unique<ComfyUiInpainter>(std::move(o));
  }
  if (name == "sdapi") {
    require(config.sdapi_url, "sdapi", "--sdapi-url", "sdapi.url", "http://127.0.0.1:7860");
    if (config.sdapi_steps < 1) throw InvalidInput("sdapi.steps must be at least 1");
    SdApiOptions o;
    o.url = config.sdapi_url;
    o.steps = config.sdapi_steps;
    o.cfg_scale = config.sdapi_cfg_scale;
    o.model = config.sdapi_model;
    o.http = http_options(config);
    return std::make_unique<SdApiInpainter>(std::move(o));
  }
  throw InvalidInput("unknown inpainter '" + name +
                     "' (model backends: " + joined(inpainter_names()) + ")");
}

std::unique_ptr<Verifier> make_verifier(const std::string& name, const BackendConfig& config) {
  if (name == "openai") {
    require(config.verifier_url, "the openai verifier", "--verifier-url", "verifier.url",
            "https://api.openai.com or http://127.0.0.1:8080 (llama.cpp)");
    if (config.verifier_model.empty())
      throw InvalidInput(
          "the openai verifier needs a model: set --verifier-model (verifier.model)");
    OpenAiVerifierOptions o;
    o.url = config.verifier_url;
    o.model = config.verifier_model;
    o.key_env = config.verifier_key_env;
    o.http = http_options(config);
    return std::make_unique<OpenAiVerifier>(std::move(o));
  }
  if (name == "ask") {
    if (!::isatty(STDIN_FILENO))
      throw InvalidInput(
          "--verifier ask needs a terminal on standard input; choose "
          "--verifier none or openai");
    const std::filesystem::path dir = config.cache_dir.empty()
                                          ? std::filesystem::temp_directory_path() / "a3syn-ask"
                                          : config.cache_dir / "ask";
    return std::make_unique<AskVerifier>(std::cin, std::cerr, true, dir);
  }
  if (name == "none") return std::make_unique<NoneVerifier>();
  throw InvalidInput("unknown verifier '" + name + "' (verifiers: " + joined(verifier_names()) +
                     ")");
}

std::unique_ptr<Inpainter> with_cache(std::unique_ptr<Inpainter> inner,
                                      const std::filesystem::path& dir) {
  if (!inner) throw InvalidInput("with_cache: no inpainter to wrap");
  return std::make_unique<CachedInpainter>(std::move(inner), dir);
}

std::unique_ptr<Verifier> with_cache(std::unique_ptr<Verifier> inner,
                                     const std::filesystem::path& dir) {
  if (!inner) throw InvalidInput("with_cache: no verifier to wrap");
  return std::make_unique<CachedVerifier>(std::move(inner), dir);
}

}  // namespace a3syn
