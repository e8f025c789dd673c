#include "a3syn/optim/sdf_field.h"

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

GridSdf::GridSdf(const SdfField& field, const Vec3& lo, const Vec3& hi, int n) : lo_(lo), hi_(hi), n_(n) {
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
}

double GridSdf::eval(const Vec3& x, Vec3* gradient) const {
  // Clamp into the box; the distance outside is added so values keep growing away from it.
  const Vec3 c = x.cwiseMax(lo_).cwiseMin(hi_);
  const Vec3 out = x - c;
  const double outside = out.norm();
  const Vec3 g = (c - lo_).cwiseProduct(inv_cell_);
  int i0[3];
  double f[3];
  for (int a = 0; a < 3; ++a) {
    i0[a] = std::clamp(static_cast<int>(std::floor(g[a])), 0, n_ - 2);
    f[a] = g[a] - i0[a];
  }
  const std::size_t n = n_;
  const double* base = v_.data() + (static_cast<std::size_t>(i0[2]) * n + i0[1]) * n + i0[0];
  const double c000 = base[0], c100 = base[1], c010 = base[n], c110 = base[n + 1];
  const double c001 = base[n * n], c101 = base[n * n + 1], c011 = base[n * n + n], c111 = base[n * n + n + 1];
  const double fx = f[0], fy = f[1], fz = f[2];
  const double c00 = c000 + fx * (c100 - c000), c10 = c010 + fx * (c110 - c010);
  const double c01 = c001 + fx * (c101 - c001), c11 = c011 + fx * (c111 - c011);
  const double c0 = c00 + fy * (c10 - c00), c1 = c01 + fy * (c11 - c01);
  const double value = c0 + fz * (c1 - c0);
  if (gradient) {
    const double dx0 = (c100 - c000) + fy * ((c110 - c010) - (c100 - c000));
    const double dx1 = (c101 - c001) + fy * ((c111 - c011) - (c101 - c001));
    const double dx = dx0 + fz * (dx1 - dx0);
    const double dy = (c10 - c00) + fz * ((c11 - c01) - (c10 - c00));
    const double dz = c1 - c0;
    Vec3 d = Vec3(dx, dy, dz).cwiseProduct(inv_cell_);
    // Clamped axes do not move the interpolant.
    for (int a = 0; a < 3; ++a)
      if (out[a] != 0.0) d[a] = 0.0;
    if (outside > 0.0) d += out / outside;
    *gradient = d;
  }
  return value + outside;
}

void GridSdf::values(std::span<const Vec3> points, std::span<double> values) const {
  for (std::size_t i = 0; i < points.size(); ++i) values[i] = eval(points[i], nullptr);
}

double GridSdf::value_and_gradient(const Vec3& x, Vec3& gradient) const { return eval(x, &gradient); }

}  // namespace a3syn
