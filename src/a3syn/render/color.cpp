#include "a3syn/render/color.h"

#include <algorithm>
#include <array>
#include <cmath>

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

double srgb_to_linear(double c) { return c <= 0.04045 ? c / 12.92 : std::pow((c + 0.055) / 1.055, 2.4); }

double linear_to_srgb(double c) {
  c = std::clamp(c, 0.0, 1.0);
  return c <= 0.0031308 ? 12.92 * c : 1.055 * std::pow(c, 1.0 / 2.4) - 0.055;
}

std::uint8_t linear_to_srgb8(double c) {
  if (!(c == c)) c = 0;  // NaN
  return static_cast<std::uint8_t>(std::lround(linear_to_srgb(c) * 255.0));
}

float srgb8_to_linear(std::uint8_t c) { return decode_table()[c]; }

Vec4f sample_texture_linear(const Texture& tex, double u, double v) {
  if (tex.width <= 0 || tex.height <= 0 ||
      tex.rgba.size() < static_cast<std::size_t>(tex.width) * tex.height * 4 || !std::isfinite(u) || !std::isfinite(v))
    return Vec4f::Ones();
  const auto& lut = decode_table();
  // Texel centres at half-integers, as the rasterizer's pixel centres.
  // Wrap first so far-away coordinates stay small.
  u -= std::floor(u);
  v -= std::floor(v);
  const double x = u * tex.width - 0.5, y = v * tex.height - 0.5;
  const double fx = std::floor(x), fy = std::floor(y);
  const float tx = static_cast<float>(x - fx), ty = static_cast<float>(y - fy);
  auto wrap = [](long long i, int n) { return static_cast<int>(((i % n) + n) % n); };
  const int x0 = wrap(static_cast<long long>(fx), tex.width), x1 = wrap(static_cast<long long>(fx) + 1, tex.width);
  const int y0 = wrap(static_cast<long long>(fy), tex.height), y1 = wrap(static_cast<long long>(fy) + 1, tex.height);
  auto texel = [&](int xi, int yi) {
    const std::uint8_t* p = &tex.rgba[(static_cast<std::size_t>(yi) * tex.width + xi) * 4];
    return Vec4f(lut[p[0]], lut[p[1]], lut[p[2]], p[3] / 255.0f);
  };
  return (1 - ty) * ((1 - tx) * texel(x0, y0) + tx * texel(x1, y0)) + ty * ((1 - tx) * texel(x0, y1) + tx * texel(x1, y1));
}

}  // namespace a3syn
