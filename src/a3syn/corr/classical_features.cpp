#include "a3syn/corr/classical_features.h"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "a3syn/core/errors.h"
#include "a3syn/core/parallel.h"
#include "a3syn/render/color.h"

namespace a3syn {
namespace {

//! Per-pixel channels, planar: L, a, b, then the orientation bins.
struct Planes {
  int w = 0, h = 0, count = 0;
  std::vector<float> v;  //!< count * w * h
  float* plane(int c) { return v.data() + static_cast<std::size_t>(c) * w * h; }
};

double lab_f(double t) {
  constexpr double e = 216.0 / 24389.0, k = 24389.0 / 27.0;
  return t > e ? std::cbrt(t) : (k * t + 16.0) / 116.0;
}

//! sRGB bytes -> CIE Lab (D65).
void lab(const Image& rgb, Planes& p) {
  for (int y = 0; y < rgb.height; ++y)
    for (int x = 0; x < rgb.width; ++x) {
      const double r = srgb8_to_linear(rgb.at(x, y, 0)), g = srgb8_to_linear(rgb.at(x, y, 1)),
                   b = srgb8_to_linear(rgb.at(x, y, 2));
      const double X = (0.4124 * r + 0.3576 * g + 0.1805 * b) / 0.95047;
      const double Y = 0.2126 * r + 0.7152 * g + 0.0722 * b;
      const double Z = (0.0193 * r + 0.1192 * g + 0.9505 * b) / 1.08883;
      const double fx = lab_f(X), fy = lab_f(Y), fz = lab_f(Z);
      const std::size_t i = static_cast<std::size_t>(y) * p.w + x;
      p.plane(0)[i] = static_cast<float>(116.0 * fy - 16.0);
      p.plane(1)[i] = static_cast<float>(500.0 * (fx - fy));
      p.plane(2)[i] = static_cast<float>(200.0 * (fy - fz));
    }
}

//! Sobel gradient of L, its magnitude split linearly between the two nearest direction bins.
void orientation(Planes& p, int bins) {
  const float* L = p.plane(0);
  const auto at = [&](int x, int y) {
    x = std::clamp(x, 0, p.w - 1);
    y = std::clamp(y, 0, p.h - 1);
    return L[static_cast<std::size_t>(y) * p.w + x];
  };
  for (int y = 0; y < p.h; ++y)
    for (int x = 0; x < p.w; ++x) {
      const double gx = (at(x + 1, y - 1) + 2 * at(x + 1, y) + at(x + 1, y + 1)) -
                        (at(x - 1, y - 1) + 2 * at(x - 1, y) + at(x - 1, y + 1));
      const double gy = (at(x - 1, y + 1) + 2 * at(x, y + 1) + at(x + 1, y + 1)) -
                        (at(x - 1, y - 1) + 2 * at(x, y - 1) + at(x + 1, y - 1));
      const double m = std::hypot(gx, gy);
      if (m == 0) continue;
      double a = std::atan2(gy, gx);
      if (a < 0) a += 2 * std::numbers::pi;
      const double f = a / (2 * std::numbers::pi) * bins;
      const int lo = static_cast<int>(std::floor(f)) % bins;
      const double t = f - std::floor(f);
      const std::size_t i = static_cast<std::size_t>(y) * p.w + x;
      p.plane(3 + lo)[i] += static_cast<float>(m * (1 - t));
      p.plane(3 + (lo + 1) % bins)[i] += static_cast<float>(m * t);
    }
}

//! Every channel to zero mean and unit deviation over the region: the descriptor then
//! compares colour and structure relative to the object rather than absolute bytes, which
//! also takes out a global brightness or tint change.
void standardise(Planes& p, const Image* mask, double colour_weight) {
  const std::size_t n = static_cast<std::size_t>(p.w) * p.h;
  std::vector<std::uint8_t> in(n, 1);
  if (mask) {
    std::size_t set = 0;
    for (std::size_t i = 0; i < n; ++i) set += in[i] = mask->data[i] >= 128;
    if (set == 0) std::fill(in.begin(), in.end(), 1);
  }
  for (int c = 0; c < p.count; ++c) {
    float* v = p.plane(c);
    double s = 0, s2 = 0, k = 0;
    for (std::size_t i = 0; i < n; ++i)
      if (in[i]) {
        s += v[i];
        s2 += static_cast<double>(v[i]) * v[i];
        ++k;
      }
    const double mean = s / k;
    const double sd = std::sqrt(std::max(s2 / k - mean * mean, 0.0));
    const double scale = (sd > 1e-6 ? 1.0 / sd : 0.0) * (c < 3 ? colour_weight : 1.0);
    for (std::size_t i = 0; i < n; ++i) v[i] = static_cast<float>((v[i] - mean) * scale);
  }
}

//! Summed-area table of one plane, (w + 1) x (h + 1).
std::vector<double> integral(const float* v, int w, int h) {
  std::vector<double> s(static_cast<std::size_t>(w + 1) * (h + 1), 0.0);
  for (int y = 0; y < h; ++y) {
    double row = 0;
    for (int x = 0; x < w; ++x) {
      row += v[static_cast<std::size_t>(y) * w + x];
      s[static_cast<std::size_t>(y + 1) * (w + 1) + x + 1] =
          s[static_cast<std::size_t>(y) * (w + 1) + x + 1] + row;
    }
  }
  return s;
}

}  // namespace

int classical_feature_dim(const ClassicalFeatureOptions& o) {
  return static_cast<int>(o.scales.size()) * 5 * (3 + o.orientation_bins);
}

FeatureMap classical_features(const Image& image, const Image* mask,
                              const ClassicalFeatureOptions& o) {
  if (image.empty()) throw InvalidInput("classical features: empty image");
  if (mask && (mask->width != image.width || mask->height != image.height || mask->channels != 1))
    throw InvalidInput("classical features: the mask must be one channel of the image's size");
  if (o.scales.empty() || o.orientation_bins < 1 || o.stride < 1 || !(o.ring >= 0) ||
      !(o.colour_weight >= 0))
    throw InvalidInput(
        "classical features: need at least one scale, one orientation bin, stride >= 1 and "
        "non-negative ring and colour weight");
  for (double s : o.scales)
    if (!(s > 0)) throw InvalidInput("classical features: scales must be positive");
  const Image rgb = to_rgb(image);
  Planes p;
  p.w = rgb.width;
  p.h = rgb.height;
  p.count = 3 + o.orientation_bins;
  p.v.assign(static_cast<std::size_t>(p.count) * p.w * p.h, 0.0f);
  lab(rgb, p);
  orientation(p, o.orientation_bins);
  standardise(p, mask, o.colour_weight);
  std::vector<std::vector<double>> sat(p.count);
  for (int c = 0; c < p.count; ++c) sat[c] = integral(p.plane(c), p.w, p.h);

  FeatureMap m;
  m.width = (p.w + o.stride - 1) / o.stride;
  m.height = (p.h + o.stride - 1) / o.stride;
  m.cell_x = m.cell_y = o.stride;
  m.dim = classical_feature_dim(o);
  m.data.assign(m.cell_count() * m.dim, 0.0f);
  std::vector<int> radius;
  for (double s : o.scales)
    radius.push_back(std::max(1, static_cast<int>(std::lround(s * std::min(p.w, p.h)))));
  const int W = p.w + 1;
  const auto box = [&](int c, int x, int y, int r) {
    const int x0 = std::clamp(x - r, 0, p.w), x1 = std::clamp(x + r + 1, 0, p.w);
    const int y0 = std::clamp(y - r, 0, p.h), y1 = std::clamp(y + r + 1, 0, p.h);
    if (x1 <= x0 || y1 <= y0) return 0.0;  // the sample lies off the image
    const std::vector<double>& s = sat[c];
    const double sum =
        s[static_cast<std::size_t>(y1) * W + x1] - s[static_cast<std::size_t>(y0) * W + x1] -
        s[static_cast<std::size_t>(y1) * W + x0] + s[static_cast<std::size_t>(y0) * W + x0];
    return sum / ((x1 - x0) * (y1 - y0));
  };
  const int block = 5 * p.count;
  const double whole = 1.0 / std::sqrt(static_cast<double>(radius.size()));
  parallel_for(
      static_cast<std::size_t>(m.height),
      [&](std::size_t j0, std::size_t j1) {
        for (int j = static_cast<int>(j0); j < static_cast<int>(j1); ++j)
          for (int i = 0; i < m.width; ++i) {
            const int cx = std::min(i * o.stride + o.stride / 2, p.w - 1);
            const int cy = std::min(j * o.stride + o.stride / 2, p.h - 1);
            float* d = m.at(i, j);
            for (std::size_t s = 0; s < radius.size(); ++s) {
              const int r = radius[s];
              const int off = static_cast<int>(std::lround(o.ring * r));
              const int sx[5] = {cx, cx - off, cx + off, cx, cx};
              const int sy[5] = {cy, cy, cy, cy - off, cy + off};
              float* b = d + s * block;
              double n2 = 0;
              for (int k = 0; k < 5; ++k)
                for (int c = 0; c < p.count; ++c) {
                  const double v = box(c, sx[k], sy[k], r);
                  b[k * p.count + c] = static_cast<float>(v);
                  n2 += v * v;
                }
              const double f = n2 > 0 ? whole / std::sqrt(n2) : 0.0;
              for (int k = 0; k < block; ++k) b[k] = static_cast<float>(b[k] * f);
            }
          }
      },
      4);
  return m;
}

}  // namespace a3syn
