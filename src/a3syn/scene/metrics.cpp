#include "a3syn/scene/metrics.h"

#include "a3syn/core/errors.h"

namespace a3syn {

PhysicalMetrics physical_metrics(const std::vector<double>& psi, const MetricOptions& options) {
  if (psi.empty()) throw InvalidInput("metrics: the object has no vertices");
  std::size_t free = 0;
  bool touching = false;
  for (double v : psi) {
    if (v >= -options.tolerance) ++free;
    if (v <= options.tolerance) touching = true;
  }
  PhysicalMetrics m;
  m.non_collision = static_cast<double>(free) / static_cast<double>(psi.size());
  m.contact = touching ? 1.0 : 0.0;
  return m;
}

PhysicalMetrics physical_metrics(const SceneSdf& sdf, const std::vector<Vec3>& vertices,
                                 const MetricOptions& options) {
  std::vector<double> psi(vertices.size());
  for (std::size_t i = 0; i < vertices.size(); ++i) psi[i] = sdf.sample(vertices[i]);
  return physical_metrics(psi, options);
}

PhysicalMetrics mean_metrics(const std::vector<PhysicalMetrics>& cases) {
  PhysicalMetrics m;
  if (cases.empty()) return m;
  m.non_collision = 0;
  for (const PhysicalMetrics& c : cases) {
    m.non_collision += c.non_collision;
    m.contact += c.contact;
  }
  m.non_collision /= static_cast<double>(cases.size());
  m.contact /= static_cast<double>(cases.size());
  return m;
}

}  // namespace a3syn
