// The TorchScript backends of a build with libtorch: torch_backends.h's functions load the
// plugin liba3syn_torch.so (torch_backends.cpp, the only code linking libtorch) on first use.
// Linking libtorch into a3syn itself cost every command, `a3syn inspect` included, about
// 0.65 s of CPU and 170 MB before main() (libtorch's static initialisers).
#include <dlfcn.h>

#include <cstdlib>
#include <system_error>
#include <vector>

#include "a3syn/backends/torch_plugin_api.h"
#include "a3syn/core/errors.h"

namespace a3syn {
namespace {

constexpr const char* kPluginName = "liba3syn_torch.so";

//! Where to look, in order: $A3SYN_TORCH_PLUGIN, beside the running program, the build tree.
std::vector<std::filesystem::path> plugin_candidates() {
  if (const char* env = std::getenv("A3SYN_TORCH_PLUGIN"); env && *env) return {env};
  std::vector<std::filesystem::path> out;
  std::error_code ec;
  const std::filesystem::path exe = std::filesystem::read_symlink("/proc/self/exe", ec);
  if (!ec) out.push_back(exe.parent_path() / kPluginName);
  out.emplace_back(A3SYN_TORCH_PLUGIN_PATH);
  return out;
}

struct Loaded {
  const TorchPluginApi* api = nullptr;
  std::string error;  //!< why api is null
};

Loaded load_plugin() {
  std::string tried;
  for (const std::filesystem::path& p : plugin_candidates()) {
    std::error_code ec;
    if (!std::filesystem::is_regular_file(p, ec)) {
      tried += (tried.empty() ? "" : ", ") + p.string() + " (not there)";
      continue;
    }
    void* handle = dlopen(p.c_str(), RTLD_NOW | RTLD_LOCAL);  // never closed: torch's globals
    if (!handle) return {nullptr, p.string() + ": " + dlerror()};
    using Entry = const TorchPluginApi* (*)();
    auto entry = reinterpret_cast<Entry>(dlsym(handle, "a3syn_torch_plugin_api"));
    if (!entry) return {nullptr, p.string() + ": not an a3syn TorchScript plugin"};
    const TorchPluginApi* api = entry();
    if (!api || api->version != kTorchPluginApiVersion)
      return {nullptr, p.string() + ": from another a3syn build (rebuild a3syn)"};
    return {api, ""};
  }
  return {nullptr, "the plugin " + std::string(kPluginName) + " was not found: tried " + tried +
                       " (set A3SYN_TORCH_PLUGIN to its path)"};
}

const Loaded& plugin() {
  static const Loaded loaded = load_plugin();  // once per process, thread-safe
  return loaded;
}

const TorchPluginApi& api_for(const std::string& what) {
  const Loaded& p = plugin();
  if (!p.api) throw InvalidInput(what + ": cannot load the TorchScript backends: " + p.error);
  return *p.api;
}

}  // namespace

bool torch_built() { return true; }

std::string torch_build_info() {
  const Loaded& p = plugin();
  return p.api ? p.api->build_info() : "built, but the plugin does not load: " + p.error;
}

std::unique_ptr<FeatureExtractor> make_torchscript_extractor(const std::filesystem::path& model,
                                                             const TorchFeatureOptions& options) {
  return api_for("--correspondence torchscript").make_extractor(model, options);
}

std::unique_ptr<ClipScorer> make_clip_scorer(const std::filesystem::path& model,
                                             const std::filesystem::path& merges,
                                             const ClipScorerOptions& options) {
  return api_for("--clip-model").make_clip_scorer(model, merges, options);
}

}  // namespace a3syn
