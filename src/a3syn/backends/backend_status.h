#pragma once
// What `a3syn backends` shows: every backend by name, whether it is built in, configured and
// reachable (one quick GET with a short time-out for the model servers).
#include <optional>
#include <string>
#include <vector>

#include "a3syn/backends/backend_config.h"

namespace a3syn {

struct BackendStatus {
  std::string name;  //!< what --proposals / --verifier / --correspondences take
  std::string role;  //!< "proposals", "verifier", "correspondences"
  bool built_in = true;
  bool configured = false;
  std::string settings;           //!< URL and model, or what is missing (never a key)
  std::optional<bool> reachable;  //!< empty when there is nothing to reach
  std::string detail;             //!< probe answer or failure
};

//! Probes each configured server with a GET of probe_timeout_s (no retries).
std::vector<BackendStatus> list_backends(const BackendConfig& config, double probe_timeout_s = 2);

}  // namespace a3syn
