#include "a3syn/scene/sdf_field.h"

#include <algorithm>
#include <cmath>

#include "a3syn/core/errors.h"

namespace a3syn {

void FunctionSdf::values(std::span<const Vec3> points, std::span<double> values) const {
  for (std::size_t i = 0; i < points.size(); ++i) values[i] = f_(points[i], nullptr);
}

void PlaneSdf::values(std::span<const Vec3> points, std::span<double> values) const {
  for (std::size_t i = 0; i < points.size(); ++i) values[i] = n_.dot(points[i]) - d_;
}

GridSdf::GridSdf(const SdfField& field, const Vec3& lo, const Vec3& hi, int n)
    : lo_(lo), hi_(hi), n_(n) {
  if (n < 2) throw InvalidInput("SDF grid resolution must be at least 2, got " + std::to_string(n));
  if (!((hi - lo).minCoeff() > 0.0)) throw InvalidInput("SDF grid box is empty");
  inv_cell_ = Vec3::Constant(n - 1).cwiseQuotient(hi - lo);
  std::vector<Vec3> pts(static_cast<std::size_t>(n) * n * n);
  for (int k = 0; k < n; ++k)
    for (int j = 0; j < n; ++j)
      for (int i = 0; i < n; ++i)
        pts[(static_cast<std::size_t>(k) * n + j) * n + i] =
            lo + Vec3(i, j, k).cwiseQuotient(inv_cell_);
  v_.resize(pts.size());
  field.values(pts, v_);
  lipschitz_ = trilinear_lipschitz(grid());
}

TrilinearGrid<double> GridSdf::grid() const {
  TrilinearGrid<double> g;
  g.values = v_.data();
  g.dims[0] = g.dims[1] = g.dims[2] = n_;
  g.lo = lo_;
  g.hi = hi_;
  g.inv_cell = inv_cell_;
  return g;
}

void GridSdf::values(std::span<const Vec3> points, std::span<double> values) const {
  trilinear_values(grid(), points, values);
}

double GridSdf::value_and_gradient(const Vec3& x, Vec3& gradient) const {
  return trilinear_sample(grid(), x, &gradient);
}

}  // namespace a3syn
