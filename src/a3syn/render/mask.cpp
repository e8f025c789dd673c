#include "a3syn/render/mask.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>
#include <vector>

#include "a3syn/core/errors.h"
#include "a3syn/core/parallel.h"

namespace a3syn {
namespace {

// Felzenszwalb-Huttenlocher 1D squared distance transform of f (n values) into d.
void edt_1d(const double* f, int n, double* d, int* v, double* z) {
  int k = 0;
  v[0] = 0;
  z[0] = -std::numeric_limits<double>::infinity();
  z[1] = std::numeric_limits<double>::infinity();
  for (int q = 1; q < n; ++q) {
    if (!std::isfinite(f[q])) continue;
    if (!std::isfinite(f[v[k]])) {  // only infinite parabolas so far: replace
      v[k] = q;
      continue;
    }
    double s = ((f[q] + double(q) * q) - (f[v[k]] + double(v[k]) * v[k])) / (2.0 * q - 2.0 * v[k]);
    while (k > 0 && s <= z[k]) {
      --k;
      s = ((f[q] + double(q) * q) - (f[v[k]] + double(v[k]) * v[k])) / (2.0 * q - 2.0 * v[k]);
    }
    ++k;
    v[k] = q;
    z[k] = s;
    z[k + 1] = std::numeric_limits<double>::infinity();
  }
  k = 0;
  for (int q = 0; q < n; ++q) {
    while (z[k + 1] < q) ++k;
    const double dq = q - v[k];
    d[q] = std::isfinite(f[v[k]]) ? dq * dq + f[v[k]] : std::numeric_limits<double>::infinity();
  }
}

}  // namespace

double default_dilation_radius(int width, int height, double fraction) {
  return fraction * std::min(width, height);
}

Image dilate_mask(const Image& mask, double radius) {
  if (mask.channels != 1) throw InvalidInput("dilate_mask: a mask has one channel, got " + std::to_string(mask.channels));
  if (!(radius >= 0) || !std::isfinite(radius)) throw InvalidInput("dilate_mask: radius must be finite and not negative");
  const int W = mask.width, H = mask.height;
  Image out(W, H, 1);
  if (mask.empty()) return out;
  const double inf = std::numeric_limits<double>::infinity();
  std::vector<double> g(static_cast<std::size_t>(W) * H);
  for (std::size_t i = 0; i < g.size(); ++i) g[i] = mask.data[i] >= 128 ? 0.0 : inf;
  // Columns, then rows, of the exact squared Euclidean distance transform.
  parallel_for(static_cast<std::size_t>(W), [&](std::size_t xb, std::size_t xe) {
    std::vector<double> f(H), d(H), z(H + 1);
    std::vector<int> v(H);
    for (std::size_t x = xb; x < xe; ++x) {
      for (int y = 0; y < H; ++y) f[y] = g[static_cast<std::size_t>(y) * W + x];
      edt_1d(f.data(), H, d.data(), v.data(), z.data());
      for (int y = 0; y < H; ++y) g[static_cast<std::size_t>(y) * W + x] = d[y];
    }
  }, 16);
  const double r2 = radius * radius;
  parallel_for(static_cast<std::size_t>(H), [&](std::size_t yb, std::size_t ye) {
    std::vector<double> d(W), z(W + 1);
    std::vector<int> v(W);
    for (std::size_t y = yb; y < ye; ++y) {
      edt_1d(&g[y * W], W, d.data(), v.data(), z.data());
      for (int x = 0; x < W; ++x) out.data[y * W + x] = d[x] <= r2 ? 255 : 0;
    }
  }, 16);
  return out;
}

}  // namespace a3syn
