#pragma once
// The paper's "verify the conversion": findings about a rig, each PASS / WARN / FAIL with its
// numbers, so a person can see why a rig is unusable.
#include <string>
#include <vector>

#include <nlohmann/json_fwd.hpp>

#include "a3syn/asset/asset.h"

namespace a3syn {

enum class CheckStatus { Pass, Warn, Fail };

struct CheckResult {
  std::string name;  //!< "weights-normalised", "inverse-bind-consistent", ...
  CheckStatus status = CheckStatus::Pass;
  std::string message;  //!< one line with the numbers ("worst row sums to 0.93 (mesh 0 vertex 12)")
};

struct RigCheckOptions {
  double weight_sum_tolerance = 1e-3;  //!< |sum - 1| above this warns
  double bind_tolerance = 1e-4;        //!< rest-vs-bind mismatch, fraction of the bbox diagonal
};

std::vector<CheckResult> check_rig(const RiggedAsset& asset, const RigCheckOptions& options = {});

bool any_failed(const std::vector<CheckResult>& results);
const char* to_string(CheckStatus s);
nlohmann::json to_json(const std::vector<CheckResult>& results);

}  // namespace a3syn
