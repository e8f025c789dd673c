#include "a3syn/pipeline/result_check.h"
#include "a3syn/core/format.h"

#include <cmath>

namespace a3syn {

namespace {

bool finite(const FitParameters& p) {
  const auto ok = [](const Vec3& v) { return v.allFinite(); };
  for (const Vec3& a : p.A)
    if (!ok(a)) return false;
  for (const Vec3& d : p.D)
    if (!ok(d)) return false;
  return ok(p.T.translation) && ok(p.T.rotation) && std::isfinite(p.T.log_scale);
}

}  // namespace

std::vector<std::string> result_problems(const PreparedScene& job, const PipelineResult& r,
                                         const ResultCheckOptions& o) {
  std::vector<std::string> problems;
  if (!finite(r.parameters)) {
    problems.push_back("the solved parameters are not finite numbers");
    return problems;
  }
  const double change = std::exp(r.parameters.T.log_scale - job.placement.log_scale);
  if (!(change <= o.max_scale_change && change >= 1.0 / o.max_scale_change)) {
    problems.push_back(
        format("the object's scale went from %.4g to %.4g (x%.3g): the kept views' "
               "matches cannot belong to one pose of this object",
               job.placement.scale(), r.parameters.T.scale(), change));
  }
  return problems;
}

}  // namespace a3syn
