#include "a3syn/backends/backend_status.h"

#include <unistd.h>

#include <cstdlib>

#include "a3syn/backends/http_client.h"
#include "a3syn/backends/openai_verifier.h"
#include "a3syn/core/errors.h"

namespace a3syn {

namespace {

//! Any HTTP answer means a server is there; its status is the detail.
void probe(BackendStatus& s, const std::string& url, const std::string& flag,
           const std::string& path, double timeout_s, const std::string& bearer = "") {
  try {
    HttpClient http(url, flag, {timeout_s, timeout_s, 0, 0});
    if (!bearer.empty()) {
      http.set_header("Authorization", "Bearer " + bearer);
      http.add_secret(bearer);
    }
    const HttpResponse r = http.get(path);
    s.reachable = true;
    s.detail = "HTTP " + std::to_string(r.status) + " from GET " + path;
  } catch (const BackendError& e) {
    s.reachable = e.status() > 0;
    s.detail = e.what();
  } catch (const InvalidInput& e) {
    s.configured = false;
    s.detail = e.what();
  }
}

BackendStatus server(const std::string& name, const std::string& role, const std::string& url,
                     const std::string& flag) {
  BackendStatus s{
      name,         role, true, !url.empty(), url.empty() ? "not configured: set " + flag : url,
      std::nullopt, ""};
  return s;
}

}  // namespace

std::vector<BackendStatus> list_backends(const BackendConfig& c, double probe_timeout_s) {
  std::vector<BackendStatus> out;

  BackendStatus comfy = server("comfyui", "proposals", c.comfyui_url, "--comfyui-url");
  if (comfy.configured) {
    comfy.settings += "; stage 1 graph " +
                      (c.comfyui_graph_stage1.empty() ? std::string("built-in")
                                                      : c.comfyui_graph_stage1.string()) +
                      ", stage 2 graph " +
                      (c.comfyui_graph_stage2.empty() ? std::string("built-in")
                                                      : c.comfyui_graph_stage2.string());
    probe(comfy, c.comfyui_url, "--comfyui-url", "/system_stats", probe_timeout_s);
  }
  out.push_back(comfy);

  BackendStatus sd = server("sdapi", "proposals", c.sdapi_url, "--sdapi-url");
  if (sd.configured) probe(sd, c.sdapi_url, "--sdapi-url", "/sdapi/v1/sd-models", probe_timeout_s);
  out.push_back(sd);

  out.push_back({"clip", "proposals", true, true,
                 "offline: the asset's own clip that fits the prompt", std::nullopt, "no server"});
  out.push_back({"oracle", "proposals", true, true,
                 "offline: renders a given target pose (benchmark)", std::nullopt, "no server"});

  BackendStatus vlm = server("openai", "verifier", c.verifier_url, "--verifier-url");
  if (vlm.configured) {
    const char* key =
        c.verifier_key_env.empty() ? nullptr : std::getenv(c.verifier_key_env.c_str());
    const bool has_key = key && *key;
    vlm.settings += "; model " + c.verifier_model + "; key from $" + c.verifier_key_env +
                    (has_key ? " (set)" : " (not set)");
    try {
      const ParsedUrl u = parse_url(c.verifier_url, "--verifier-url");
      probe(vlm, u.origin, "--verifier-url", openai_path(c.verifier_url, "models"), probe_timeout_s,
            has_key ? key : "");
    } catch (const InvalidInput& e) {
      vlm.configured = false;
      vlm.detail = e.what();
    }
  }
  out.push_back(vlm);

  const bool tty = ::isatty(STDIN_FILENO);
  out.push_back({"ask", "verifier", true, true, "asks y/n on the terminal", tty,
                 tty ? "standard input is a terminal" : "standard input is not a terminal"});
  out.push_back(
      {"none", "verifier", true, true, "accepts every proposal", std::nullopt, "no server"});
  out.push_back({"ids", "correspondences", true, true,
                 "offline: exact, from our own renders (clip, oracle)", std::nullopt, "no server"});
  out.push_back({"classical", "correspondences", true, true,
                 "offline: weight-free features (docs/features.md)", std::nullopt, "no model"});
  return out;
}

}  // namespace a3syn
