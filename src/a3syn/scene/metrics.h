#pragma once
// The paper's physical metrics (as GenZI defines them), read from the scene SDF psi.
#include <vector>

#include "a3syn/scene/scene_sdf.h"

namespace a3syn {

struct MetricOptions {
  //! Slack for meshes resting exactly on a surface: a vertex with psi >= -tolerance counts
  //! as not colliding, and psi <= tolerance as touching.
  double tolerance = 0.0;
};

struct PhysicalMetrics {
  double non_collision = 1.0;  //!< fraction of vertices with psi >= -tolerance
  double contact = 0.0;        //!< 1 if any vertex has psi <= tolerance, else 0
};

//! Metrics of one posed object from its vertices' SDF values (#V).
PhysicalMetrics physical_metrics(const std::vector<double>& psi, const MetricOptions& options = {});

//! Same, sampling the SDF at the object's world-space vertices (#V).
PhysicalMetrics physical_metrics(const SceneSdf& sdf, const std::vector<Vec3>& vertices,
                                 const MetricOptions& options = {});

//! Batch means (the paper's table rows); an empty batch gives non_collision 1, contact 0.
PhysicalMetrics mean_metrics(const std::vector<PhysicalMetrics>& cases);

}  // namespace a3syn
