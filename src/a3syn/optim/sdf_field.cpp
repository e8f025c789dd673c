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
  // In a cell, d/dx of the trilinear interpolant blends the cell's x-edge slopes, so its
  // size is at most the largest x-edge slope; likewise y and z.
  double L[3] = {0, 0, 0};
  const std::size_t N = n;
  for (int k = 0; k < n; ++k)
    for (int j = 0; j < n; ++j)
      for (int i = 0; i < n; ++i) {
        const std::size_t id = (static_cast<std::size_t>(k) * N + j) * N + i;
        if (i + 1 < n) L[0] = std::max(L[0], std::abs(v_[id + 1] - v_[id]) * inv_cell_.x());
        if (j + 1 < n) L[1] = std::max(L[1], std::abs(v_[id + N] - v_[id]) * inv_cell_.y());
        if (k + 1 < n) L[2] = std::max(L[2], std::abs(v_[id + N * N] - v_[id]) * inv_cell_.z());
      }
  lipschitz_ = std::sqrt(L[0] * L[0] + L[1] * L[1] + L[2] * L[2]) + 1.0;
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
  const double c001 = base[n * n], c101 = base[n * n + 1], c011 = base[n * n + n],
               c111 = base[n * n + n + 1];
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
  // Value-only fast path of eval: no gradient, the distance outside the box only when a
  // coordinate was clamped.
  const double lo[3] = {lo_.x(), lo_.y(), lo_.z()}, hi[3] = {hi_.x(), hi_.y(), hi_.z()};
  const double inv[3] = {inv_cell_.x(), inv_cell_.y(), inv_cell_.z()};
  const std::size_t n = n_;
  const int top = n_ - 2;
  const double* grid = v_.data();
  for (std::size_t i = 0; i < points.size(); ++i) {
    double f[3], out2 = 0.0;
    int i0[3];
    for (int a = 0; a < 3; ++a) {
      double x = points[i][a];
      if (x < lo[a]) {
        out2 += (lo[a] - x) * (lo[a] - x);
        x = lo[a];
      } else if (x > hi[a]) {
        out2 += (x - hi[a]) * (x - hi[a]);
        x = hi[a];
      }
      const double g = (x - lo[a]) * inv[a];
      int c = static_cast<int>(g);  // g >= 0, so truncation is floor
      c = c > top ? top : c;
      i0[a] = c;
      f[a] = g - c;
    }
    const double* base = grid + (static_cast<std::size_t>(i0[2]) * n + i0[1]) * n + i0[0];
    const double c00 = base[0] + f[0] * (base[1] - base[0]);
    const double c10 = base[n] + f[0] * (base[n + 1] - base[n]);
    const double c01 = base[n * n] + f[0] * (base[n * n + 1] - base[n * n]);
    const double c11 = base[n * n + n] + f[0] * (base[n * n + n + 1] - base[n * n + n]);
    const double c0 = c00 + f[1] * (c10 - c00), c1 = c01 + f[1] * (c11 - c01);
    const double v = c0 + f[2] * (c1 - c0);
    values[i] = out2 > 0.0 ? v + std::sqrt(out2) : v;
  }
}

double GridSdf::value_and_gradient(const Vec3& x, Vec3& gradient) const {
  return eval(x, &gradient);
}

}  // namespace a3syn
