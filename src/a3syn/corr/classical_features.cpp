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
  const float* plane(int c) const { return v.data() + static_cast<std::size_t>(c) * w * h; }
};

double lab_f(double t) {
  constexpr double e = 216.0 / 24389.0, k = 24389.0 / 27.0;
  return t > e ? std::cbrt(t) : (k * t + 16.0) / 116.0;
}

//! CIE L* from lab_f of the relative luminance.
double lightness(double f_of_y) { return 116.0 * f_of_y - 16.0; }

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
      p.plane(0)[i] = static_cast<float>(lightness(fy));
      p.plane(1)[i] = static_cast<float>(500.0 * (fx - fy));
      p.plane(2)[i] = static_cast<float>(200.0 * (fy - fz));
    }
}

//! sRGB bytes -> CIE L (as lab) and the log-chromaticities log(R/G), log(B/G) of linear RGB.
//! The small offset keeps black pixels finite (at chromaticity 0) and damps the quantisation
//! noise of dark ones.
void lightness_log_chroma(const Image& rgb, Planes& p) {
  constexpr double offset = 0.005;  // linear radiance, about one 8-bit step at sRGB 20
  for (int y = 0; y < rgb.height; ++y)
    for (int x = 0; x < rgb.width; ++x) {
      const double r = srgb8_to_linear(rgb.at(x, y, 0)), g = srgb8_to_linear(rgb.at(x, y, 1)),
                   b = srgb8_to_linear(rgb.at(x, y, 2));
      const double Y = 0.2126 * r + 0.7152 * g + 0.0722 * b;
      const std::size_t i = static_cast<std::size_t>(y) * p.w + x;
      p.plane(0)[i] = static_cast<float>(lightness(lab_f(Y)));
      p.plane(1)[i] = static_cast<float>(std::log((r + offset) / (g + offset)));
      p.plane(2)[i] = static_cast<float>(std::log((b + offset) / (g + offset)));
    }
}

//! Sobel gradient of plane source, its magnitude split linearly between the two nearest of
//! the direction bins in planes first to first + bins - 1.
void orientation(Planes& p, int source, int first, int bins, bool signed_directions) {
  const float* L = p.plane(source);
  const double turn = signed_directions ? 2 * std::numbers::pi : std::numbers::pi;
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
      double a = std::fmod(std::atan2(gy, gx) + 2 * std::numbers::pi, turn);
      const double f = a / turn * bins;
      const int lo = static_cast<int>(std::floor(f)) % bins;
      const double t = f - std::floor(f);
      const std::size_t i = static_cast<std::size_t>(y) * p.w + x;
      p.plane(first + lo)[i] += static_cast<float>(m * (1 - t));
      p.plane(first + (lo + 1) % bins)[i] += static_cast<float>(m * t);
    }
}

//! Every channel to zero mean and unit deviation over the region: the descriptor then
//! compares colour and structure relative to the object rather than absolute bytes, which
//! also takes out a global brightness or tint change.
//! Channels first to last - 1 only, channel c then times weight[c]; a deviation below
//! floor[c] counts as floor[c] (0: a constant channel becomes 0). Background pixels (in[i] ==
//! 0 within the region) are set to 0 when zero_out.
void standardise(Planes& p, const std::vector<std::uint8_t>& in, int first, int last,
                 const std::vector<double>& weight, const std::vector<double>& floor,
                 const std::vector<std::uint8_t>* zero_out) {
  const std::size_t n = static_cast<std::size_t>(p.w) * p.h;
  for (int c = first; c < last; ++c) {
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
    const double unit = floor[c] > 0 ? 1.0 / std::max(sd, floor[c]) : (sd > 1e-6 ? 1.0 / sd : 0.0);
    const double scale = unit * weight[c];
    for (std::size_t i = 0; i < n; ++i)
      v[i] = zero_out && (*zero_out)[i] ? 0.0f : static_cast<float>((v[i] - mean) * scale);
  }
}

//! The mask's pixels (all when null or empty of set pixels).
std::vector<std::uint8_t> region_pixels(const Image* mask, std::size_t n) {
  std::vector<std::uint8_t> in(n, 1);
  if (!mask) return in;
  std::size_t set = 0;
  for (std::size_t i = 0; i < n; ++i) set += in[i] = mask->data[i] >= 128;
  if (set == 0) std::fill(in.begin(), in.end(), 1);
  return in;
}

//! Background pixels of the region: colour within about delta_e of a colour on the region's
//! border (a region pixel next to an outside pixel or the image's edge). Colours are binned in
//! cubes of side delta_e; a pixel is background when its cube or a neighbouring one holds a
//! border colour (so the tolerance is delta_e to twice that).
std::vector<std::uint8_t> background_pixels(Planes& p, const std::vector<std::uint8_t>& in,
                                            double delta_e) {
  const int w = p.w, h = p.h;
  const float *L = p.plane(0), *A = p.plane(1), *B = p.plane(2);
  // L in [0, 100], a and b within [-128, 128) for sRGB.
  const int nl = static_cast<int>(std::ceil(101 / delta_e)) + 2;
  const int na = static_cast<int>(std::ceil(256 / delta_e)) + 2;
  const auto cube = [&](std::size_t i, int& l, int& a, int& b) {
    l = std::clamp(static_cast<int>(L[i] / delta_e) + 1, 0, nl - 1);
    a = std::clamp(static_cast<int>((A[i] + 128) / delta_e) + 1, 0, na - 1);
    b = std::clamp(static_cast<int>((B[i] + 128) / delta_e) + 1, 0, na - 1);
  };
  std::vector<std::uint8_t> seen(static_cast<std::size_t>(nl) * na * na, 0);
  const auto idx = [&](int l, int a, int b) {
    return (static_cast<std::size_t>(l) * na + a) * na + b;
  };
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x) {
      const std::size_t i = static_cast<std::size_t>(y) * w + x;
      if (!in[i]) continue;
      bool border = x == 0 || y == 0 || x == w - 1 || y == h - 1;
      for (int k = 0; k < 4 && !border; ++k) {
        const int dx = k == 0 ? -1 : k == 1 ? 1 : 0, dy = k == 2 ? -1 : k == 3 ? 1 : 0;
        border = !in[static_cast<std::size_t>(y + dy) * w + x + dx];
      }
      if (!border) continue;
      int l = 0, a = 0, b = 0;
      cube(i, l, a, b);
      for (int dl = -1; dl <= 1; ++dl)
        for (int da = -1; da <= 1; ++da)
          for (int db = -1; db <= 1; ++db)
            seen[idx(std::clamp(l + dl, 0, nl - 1), std::clamp(a + da, 0, na - 1),
                     std::clamp(b + db, 0, na - 1))] = 1;
    }
  std::vector<std::uint8_t> bg(in.size(), 0);
  for (std::size_t i = 0; i < in.size(); ++i) {
    if (!in[i]) continue;
    int l = 0, a = 0, b = 0;
    cube(i, l, a, b);
    bg[i] = seen[idx(l, a, b)];
  }
  return bg;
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

void check_inputs(const Image& image, const Image* mask, const ClassicalFeatureOptions& o) {
  if (image.empty()) throw InvalidInput("classical features: empty image");
  if (mask && (mask->width != image.width || mask->height != image.height || mask->channels != 1))
    throw InvalidInput("classical features: the mask must be one channel of the image's size");
  if (o.scales.empty() || o.orientation_bins < 1 || o.stride < 1 || !(o.ring >= 0) ||
      !(o.colour_weight >= 0) || !(o.background_delta_e >= 0) || !(o.lightness_weight >= 0))
    throw InvalidInput(
        "classical features: need at least one scale, one orientation bin, stride >= 1 and "
        "non-negative ring, colour and lightness weights and background distance");
  if (o.log_chroma && o.background_delta_e > 0)
    throw InvalidInput(
        "classical features: background suppression measures CIE Lab distances, not with "
        "log-chromaticity colour");
  for (double s : o.scales)
    if (!(s > 0)) throw InvalidInput("classical features: scales must be positive");
}

//! Planes: colour (L, a, b or L and the two log-chromaticities), the orientation histogram of
//! L, then with chroma_gradients those of the two chroma channels.
int plane_count(const ClassicalFeatureOptions& o) {
  return 3 + o.orientation_bins * (o.chroma_gradients ? 3 : 1);
}

//! The per-pixel planes standardised over the region; bg gets the suppressed background
//! pixels (empty: none suppressed).
Planes feature_planes(const Image& image, const Image* mask, const ClassicalFeatureOptions& o,
                      std::vector<std::uint8_t>& bg) {
  const Image rgb = to_rgb(image);
  Planes p;
  p.w = rgb.width;
  p.h = rgb.height;
  p.count = plane_count(o);
  p.v.assign(static_cast<std::size_t>(p.count) * p.w * p.h, 0.0f);
  if (o.log_chroma)
    lightness_log_chroma(rgb, p);
  else
    lab(rgb, p);
  const int bins = o.orientation_bins;
  // Per channel: weight and deviation floor. Chromaticity's floor (0.05 in log, about five
  // 8-bit steps) keeps a grey object's quantisation noise from being blown up to unit size.
  std::vector<double> weight(p.count, 1.0), floor(p.count, 0.0), ones(p.count, 1.0);
  for (int c = 0; c < 3; ++c) weight[c] = o.colour_weight;
  weight[0] *= o.lightness_weight;
  for (int c = 3; c < 3 + bins; ++c) weight[c] = o.lightness_weight;
  if (o.log_chroma) floor[1] = floor[2] = 0.05;
  const auto histograms = [&] {
    orientation(p, 0, 3, bins, o.signed_orientation);
    if (o.chroma_gradients) {
      orientation(p, 1, 3 + bins, bins, o.signed_orientation);
      orientation(p, 2, 3 + 2 * bins, bins, o.signed_orientation);
    }
  };
  const std::size_t n = static_cast<std::size_t>(p.w) * p.h;
  std::vector<std::uint8_t> in = region_pixels(mask, n);
  bg.clear();
  if (o.background_delta_e > 0) {
    bg = background_pixels(p, in, o.background_delta_e);
    std::vector<std::uint8_t> object(n);
    std::size_t left = 0;
    for (std::size_t i = 0; i < n; ++i) left += object[i] = in[i] && !bg[i];
    // Nearly all background (a blank proposal): as without suppression.
    if (left >= 64)
      in.swap(object);
    else
      bg.clear();
  }
  if (!bg.empty()) {
    // Colour first, background to the mean; the gradients then see the object against 0.
    standardise(p, in, 0, 3, ones, floor, &bg);
    histograms();
    for (int c = 0; c < 3; ++c)
      for (std::size_t i = 0; i < n; ++i) p.plane(c)[i] *= static_cast<float>(weight[c]);
    standardise(p, in, 3, p.count, weight, floor, &bg);
  } else {
    histograms();
    standardise(p, in, 0, p.count, weight, floor, nullptr);
  }
  return p;
}

}  // namespace

int classical_feature_dim(const ClassicalFeatureOptions& o) {
  return static_cast<int>(o.scales.size()) * 5 * plane_count(o);
}

FeatureMap classical_features(const Image& image, const Image* mask,
                              const ClassicalFeatureOptions& o) {
  check_inputs(image, mask, o);
  std::vector<std::uint8_t> bg;
  const Planes p = feature_planes(image, mask, o, bg);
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
            if (!bg.empty() && bg[static_cast<std::size_t>(cy) * p.w + cx]) continue;  // zero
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
