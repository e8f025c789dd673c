#include "a3syn/optim/scene_sdf_field.h"

#include <algorithm>
#include <cmath>

namespace a3syn {

SceneSdfField::SceneSdfField(const SceneSdf& sdf) : sdf_(sdf) {
  const SdfGrid& g = sdf.grid();
  double L[3] = {0, 0, 0};
  for (int k = 0; k < g.dims[2]; ++k)
    for (int j = 0; j < g.dims[1]; ++j)
      for (int i = 0; i < g.dims[0]; ++i) {
        const double v = sdf.at(i, j, k);
        if (i + 1 < g.dims[0]) L[0] = std::max(L[0], std::abs(sdf.at(i + 1, j, k) - v));
        if (j + 1 < g.dims[1]) L[1] = std::max(L[1], std::abs(sdf.at(i, j + 1, k) - v));
        if (k + 1 < g.dims[2]) L[2] = std::max(L[2], std::abs(sdf.at(i, j, k + 1) - v));
      }
  // Float samples: a little slack for their rounding in the interpolation.
  lipschitz_ = (1.0 + 1e-5) * std::sqrt(L[0] * L[0] + L[1] * L[1] + L[2] * L[2]) / g.voxel + 1.0;
}

void SceneSdfField::values(std::span<const Vec3> points, std::span<double> values) const {
  for (std::size_t i = 0; i < points.size(); ++i) values[i] = sdf_.sample(points[i]);
}

}  // namespace a3syn
