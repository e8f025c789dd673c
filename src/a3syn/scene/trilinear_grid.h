#pragma once
// Trilinear sampling of a dense scalar grid over an axis-aligned box, extended outside it: a
// point outside is clamped onto the box and its distance to the box is added, so a distance
// field keeps growing away from the grid. The one kernel behind every grid field (SceneSdf,
// GridSdf); inline because the SDF loss calls it per vertex and step.
#include <algorithm>
#include <cmath>
#include <cstddef>
#include <span>
#include <type_traits>

#include "a3syn/core/math.h"

namespace a3syn {

//! dims[0] * dims[1] * dims[2] samples (x fastest) spanning [lo, hi]; an axis with one sample
//! is flat (its coordinate does not change the value).
template <class T>
struct TrilinearGrid {
  const T* values = nullptr;
  int dims[3] = {0, 0, 0};
  Vec3 lo = Vec3::Zero(), hi = Vec3::Zero();
  Vec3 inv_cell = Vec3::Zero();  //!< samples per unit length along each axis, 0 on flat axes
};

namespace detail {

//! The cell of p: offset of its lowest corner, that corner's indices, the corner strides (0 on
//! flat axes), the fractions inside the cell and the vector from the box to p (zero inside).
template <class T>
inline std::size_t trilinear_cell(const TrilinearGrid<T>& g, const Vec3& p, int (&corner)[3],
                                  std::size_t (&step)[3], double (&f)[3], double (&out)[3]) {
  const std::size_t nx = static_cast<std::size_t>(g.dims[0]);
  const std::size_t nxy = nx * static_cast<std::size_t>(g.dims[1]);
  const std::size_t full[3] = {1, nx, nxy};
  std::size_t offset = 0;
  for (int a = 0; a < 3; ++a) {
    double x = p[a];
    out[a] = 0.0;
    // Written so that NaN takes this branch: it reads the box's corner cell (and the sample is
    // NaN) instead of indexing with a NaN converted to int.
    if (!(x >= g.lo[a])) {
      out[a] = x - g.lo[a];
      x = g.lo[a];
    } else if (x > g.hi[a]) {
      out[a] = x - g.hi[a];
      x = g.hi[a];
    }
    const double u = (x - g.lo[a]) * g.inv_cell[a];
    const int top = g.dims[a] > 1 ? g.dims[a] - 2 : 0;
    int c = static_cast<int>(u);  // u >= 0, so truncation is floor
    c = c > top ? top : c;
    corner[a] = c;
    f[a] = u - c;
    offset += static_cast<std::size_t>(c) * full[a];
    step[a] = g.dims[a] > 1 ? full[a] : 0;
  }
  return offset;
}

//! The hook that reads nothing extra (see trilinear_sample).
struct NoCellHook {
  void operator()(const int (&)[3], const std::size_t (&)[3]) const {}
};

}  // namespace detail

//! Value at p; with gradient, also the exact gradient of the function evaluated (clamped
//! axes contribute only the direction away from the box). before_read(corner, step) is called
//! with the cell's lowest corner (indices) and strides before its eight values are read: a
//! grid computed on demand fills them there (scene_sdf.h).
template <class T, class Hook = detail::NoCellHook>
inline double trilinear_sample(const TrilinearGrid<T>& g, const Vec3& p, Vec3* gradient,
                               const Hook& before_read = {}) {
  int corner[3];
  std::size_t s[3];
  double f[3], out[3];
  const std::size_t offset = detail::trilinear_cell(g, p, corner, s, f, out);
  before_read(corner, s);
  const T* b = g.values + offset;
  const double c000 = b[0], c100 = b[s[0]], c010 = b[s[1]], c110 = b[s[1] + s[0]];
  const double c001 = b[s[2]], c101 = b[s[2] + s[0]], c011 = b[s[2] + s[1]],
               c111 = b[s[2] + s[1] + s[0]];
  const double c00 = c000 + f[0] * (c100 - c000), c10 = c010 + f[0] * (c110 - c010);
  const double c01 = c001 + f[0] * (c101 - c001), c11 = c011 + f[0] * (c111 - c011);
  const double c0 = c00 + f[1] * (c10 - c00), c1 = c01 + f[1] * (c11 - c01);
  const double value = c0 + f[2] * (c1 - c0);
  const double out2 = out[0] * out[0] + out[1] * out[1] + out[2] * out[2];
  const double outside = !(out2 <= 0.0) ? std::sqrt(out2) : 0.0;  // NaN stays NaN
  if (gradient) {
    const double dx0 = (c100 - c000) + f[1] * ((c110 - c010) - (c100 - c000));
    const double dx1 = (c101 - c001) + f[1] * ((c111 - c011) - (c101 - c001));
    Vec3 d(dx0 + f[2] * (dx1 - dx0), (c10 - c00) + f[2] * ((c11 - c01) - (c10 - c00)), c1 - c0);
    d = d.cwiseProduct(g.inv_cell);
    for (int a = 0; a < 3; ++a)
      if (out[a] != 0.0) d[a] = out[a] / outside;
    *gradient = d;
  }
  return value + outside;
}

//! trilinear_sample's value at every point (values.size() == points.size()).
template <class T, class Hook = detail::NoCellHook>
inline void trilinear_values(const TrilinearGrid<T>& g, std::span<const Vec3> points,
                             std::span<double> values, const Hook& before_read = {}) {
  for (std::size_t i = 0; i < points.size(); ++i)
    values[i] = trilinear_sample(g, points[i], static_cast<Vec3*>(nullptr), before_read);
}

//! An upper bound of |gradient| of trilinear_sample everywhere: inside a cell the derivative
//! along an axis blends that axis' edge slopes, so the largest edge slope per axis bounds it;
//! outside the box the distance term adds at most 1.
template <class T>
double trilinear_lipschitz(const TrilinearGrid<T>& g) {
  double L[3] = {0, 0, 0};
  const std::size_t nx = g.dims[0], ny = g.dims[1], nxy = nx * ny;
  for (int k = 0; k < g.dims[2]; ++k)
    for (int j = 0; j < g.dims[1]; ++j)
      for (int i = 0; i < g.dims[0]; ++i) {
        const std::size_t id = (static_cast<std::size_t>(k) * ny + j) * nx + i;
        const double v = g.values[id];
        if (i + 1 < g.dims[0]) L[0] = std::max(L[0], std::abs(g.values[id + 1] - v));
        if (j + 1 < g.dims[1]) L[1] = std::max(L[1], std::abs(g.values[id + nx] - v));
        if (k + 1 < g.dims[2]) L[2] = std::max(L[2], std::abs(g.values[id + nxy] - v));
      }
  for (int a = 0; a < 3; ++a) L[a] *= g.inv_cell[a];
  double inside = std::sqrt(L[0] * L[0] + L[1] * L[1] + L[2] * L[2]);
  // Float samples: a little slack for their rounding in the interpolation.
  if constexpr (std::is_same_v<T, float>) inside *= 1.0 + 1e-5;
  return inside + 1.0;
}

}  // namespace a3syn
