// a3syn backends [--config FILE] [backend flags] [--json]: every backend by name, whether it
// is built in, configured and reachable.
#include <iostream>
#include <nlohmann/json.hpp>

#include "a3syn/backends/backend_status.h"
#include "a3syn/backends/torch_backends.h"
#include "backend_options.h"
#include "cli_util.h"

namespace a3syn::cli {

namespace {

std::string yes_no(bool b) { return b ? "yes" : "no"; }

std::string pad(std::string s, std::size_t width) {
  if (s.size() < width) s.append(width - s.size(), ' ');
  return s;
}

}  // namespace

void register_backends(CLI::App& app) {
  auto* cmd =
      app.add_subcommand("backends", "list the model backends: built in, configured, reachable");
  static BackendConfig config;
  static bool json = false;
  static double probe_timeout = 2;
  add_backend_options(*cmd, config);
  cmd->add_flag("--json", json, "print JSON instead of a table");
  cmd->add_option("--probe-timeout", probe_timeout, "seconds for each reachability check")
      ->check(CLI::PositiveNumber);
  cmd->callback([] {
    detail("probing the configured servers (" + std::to_string(probe_timeout) + " s each)");
    std::vector<BackendStatus> list = list_backends(config, probe_timeout);
    // The TorchScript backends are a part of the build that may be missing.
    const std::string torch = torch_build_info();
    list.push_back({"torchscript", "correspondences", torch_built(),
                    torch_built() && !config.feature_model.empty(),
                    config.feature_model.empty() ? "needs --feature-model FILE (docs/features.md)"
                                                 : "model " + config.feature_model.string(),
                    std::nullopt, torch});
    list.push_back({"clip-score", "metric", torch_built(),
                    torch_built() && !config.clip_model.empty() && !config.clip_vocab.empty(),
                    config.clip_model.empty()
                        ? "needs --clip-model FILE and --clip-vocab FILE (docs/features.md)"
                        : "model " + config.clip_model.string(),
                    std::nullopt, torch});
    if (json) {
      nlohmann::json out = nlohmann::json::array();
      for (const BackendStatus& s : list)
        out.push_back({{"name", s.name},
                       {"role", s.role},
                       {"built_in", s.built_in},
                       {"configured", s.configured},
                       {"settings", s.settings},
                       {"reachable", s.reachable ? nlohmann::json(*s.reachable) : nlohmann::json()},
                       {"detail", s.detail}});
      std::cout << out.dump(1) << "\n";
      return;
    }
    std::cout << pad("name", 13) << pad("role", 17) << pad("built in", 10) << pad("configured", 12)
              << pad("reachable", 11) << "settings\n";
    for (const BackendStatus& s : list) {
      std::cout << pad(s.name, 13) << pad(s.role, 17) << pad(yes_no(s.built_in), 10)
                << pad(yes_no(s.configured), 12)
                << pad(s.reachable ? yes_no(*s.reachable) : "-", 11) << s.settings << "\n";
      if ((s.reachable && !*s.reachable) || common_flags().verbose > 0 || !s.built_in)
        std::cout << pad("", 13) << s.detail << "\n";
    }
  });
}

}  // namespace a3syn::cli
