#include "a3syn/render/color.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>

namespace a3syn {
namespace {

const std::array<float, 256>& decode_table() {
  static const std::array<float, 256> table = [] {
    std::array<float, 256> t{};
    for (int i = 0; i < 256; ++i) t[i] = static_cast<float>(srgb_to_linear(i / 255.0));
    return t;
  }();
  return table;
}

}  // namespace

double srgb_to_linear(double c) {
  return c <= 0.04045 ? c / 12.92 : std::pow((c + 0.055) / 1.055, 2.4);
}

double linear_to_srgb(double c) {
  c = std::clamp(c, 0.0, 1.0);
  return c <= 0.0031308 ? 12.92 * c : 1.055 * std::pow(c, 1.0 / 2.4) - 0.055;
}

namespace {

// Byte b is the encoding of c when the encoded value * 255 lies in [b - 0.5, b + 0.5), that
// is c in [threshold[b - 1], threshold[b]). The bins of the coarse table are narrower than
// the closest two thresholds, so one comparison fixes its guess: exact, without pow.
constexpr int kBins = 4096;
struct EncodeTables {
  std::array<double, 256> threshold{};
  std::array<std::uint8_t, kBins + 1> guess{};
  EncodeTables() {
    for (int b = 0; b < 255; ++b) threshold[b] = srgb_to_linear((b + 0.5) / 255.0);
    threshold[255] = std::numeric_limits<double>::infinity();
    int b = 0;
    for (int i = 0; i <= kBins; ++i) {
      while (threshold[b] <= static_cast<double>(i) / kBins) ++b;
      guess[i] = static_cast<std::uint8_t>(b);
    }
  }
};
const EncodeTables encode_tables;

}  // namespace

std::uint8_t linear_to_srgb8(double c) {
  if (!(c > 0)) return 0;  // also NaN
  if (c >= 1) return 255;
  const EncodeTables& t = encode_tables;
  int b = t.guess[static_cast<int>(c * kBins)];
  if (c >= t.threshold[b]) ++b;
  return static_cast<std::uint8_t>(b);
}

float srgb8_to_linear(std::uint8_t c) { return decode_table()[c]; }

Vec4f sample_texture_linear(const Texture& tex, double u, double v) {
  if (tex.width <= 0 || tex.height <= 0 ||
      tex.rgba->size() < static_cast<std::size_t>(tex.width) * tex.height * 4 ||
      !std::isfinite(u) || !std::isfinite(v))
    return Vec4f::Ones();
  const auto& lut = decode_table();
  // Texel centres at half-integers, as the rasterizer's pixel centres.
  // Wrap first so far-away coordinates stay small.
  u -= std::floor(u);
  v -= std::floor(v);
  const double x = u * tex.width - 0.5, y = v * tex.height - 0.5;
  const double fx = std::floor(x), fy = std::floor(y);
  const float tx = static_cast<float>(x - fx), ty = static_cast<float>(y - fy);
  // After the wrap above x lies in [-0.5, width - 0.5): neighbours wrap by at most one.
  int x0 = static_cast<int>(fx), y0 = static_cast<int>(fy);
  int x1 = x0 + 1, y1 = y0 + 1;
  if (x0 < 0) x0 += tex.width;
  if (y0 < 0) y0 += tex.height;
  if (x1 >= tex.width) x1 -= tex.width;
  if (y1 >= tex.height) y1 -= tex.height;
  x0 = std::clamp(x0, 0, tex.width - 1);  // guards u = 1 - tiny rounding to width
  y0 = std::clamp(y0, 0, tex.height - 1);
  x1 = std::clamp(x1, 0, tex.width - 1);
  y1 = std::clamp(y1, 0, tex.height - 1);
  auto texel = [&](int xi, int yi) {
    const std::uint8_t* p = &(*tex.rgba)[(static_cast<std::size_t>(yi) * tex.width + xi) * 4];
    return Vec4f(lut[p[0]], lut[p[1]], lut[p[2]], p[3] / 255.0f);
  };
  return (1 - ty) * ((1 - tx) * texel(x0, y0) + tx * texel(x1, y0)) +
         ty * ((1 - tx) * texel(x0, y1) + tx * texel(x1, y1));
}

}  // namespace a3syn
