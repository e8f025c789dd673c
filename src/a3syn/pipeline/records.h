#pragma once
// Stage results as JSON (the resume records of the output directory) and back.
#include <nlohmann/json.hpp>
#include <vector>

#include "a3syn/optim/fit.h"

namespace a3syn {

nlohmann::json to_json(const FitParameters& p);
//! InvalidInput naming `what` for a malformed record.
FitParameters parameters_from_json(const nlohmann::json& j, const std::string& what);

nlohmann::json to_json(const LossTerms& t);
LossTerms terms_from_json(const nlohmann::json& j);

nlohmann::json to_json(const std::vector<StepRecord>& log);
std::vector<StepRecord> log_from_json(const nlohmann::json& j, const std::string& what);

nlohmann::json to_json(const Camera& c);

}  // namespace a3syn
