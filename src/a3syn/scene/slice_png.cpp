#include "a3syn/scene/slice_png.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <numbers>
#include <string>
#include <vector>

#include "a3syn/core/errors.h"
#include "a3syn/core/png_io.h"
#include "a3syn/core/text.h"

namespace a3syn {
namespace {

const Rgb8 kBlack{0, 0, 0}, kText{40, 40, 40};

//! The diverging map: t in [-1, 1], -1 blue, 0 near white, +1 red (ColorBrewer RdBu ends).
Vec3 diverging(double t) {
  const Vec3 blue(33, 102, 172), white(247, 247, 247), red(178, 24, 43);
  t = std::clamp(t, -1.0, 1.0);
  return t < 0 ? white + (-t) * (blue - white) : white + t * (red - white);
}

std::string number(double v) {
  char s[32];
  std::snprintf(s, sizeof s, "%.3g", std::abs(v) < 1e-12 ? 0.0 : v);
  return s;
}

}  // namespace

Image sdf_slice_image(const SceneSdf& sdf, int axis, double at, int scale) {
  if (axis < 0 || axis > 2) throw InvalidInput("slice axis must be x, y or z");
  const SdfGrid& g = sdf.grid();
  // Image axes (u to the right, v up): x slice -> (z, y), y slice -> (x, z), z slice -> (x, y).
  const int ua = axis == 0 ? 2 : 0;
  const int va = axis == 1 ? 2 : 1;
  // Big enough to read: the longer side at least 384 px unless the shorter reaches 256.
  scale = std::max(2, scale);
  while (std::max(g.dims[ua], g.dims[va]) * scale < 512 &&
         std::min(g.dims[ua], g.dims[va]) * scale < 256)
    ++scale;
  const int fw = g.dims[ua] * scale, fh = g.dims[va] * scale;
  const int bar_h = std::max(fh, 240);  // the colour bar keeps its labels apart
  const int left = 100, top = 70, right = 160, bottom = 104;
  Image img(std::max(left + fw + right, 620), top + bar_h + bottom, 3, 255);

  // Samples first: each sign gets the full half of the map (a two-slope diverging norm), so a
  // thin solid's inside reads as clearly as the wide space around it.
  const double step = g.voxel / scale;
  std::vector<double> psi(static_cast<std::size_t>(fw) * fh);
  double lo = 0, hi = 0;
  for (int y = 0; y < fh; ++y)
    for (int x = 0; x < fw; ++x) {
      Vec3 p;
      p[axis] = at;
      p[ua] = g.origin[ua] + (x + 0.5) * step - 0.5 * g.voxel;
      p[va] = g.origin[va] + (fh - 1 - y + 0.5) * step - 0.5 * g.voxel;
      const double s = sdf.sample(p);
      psi[static_cast<std::size_t>(y) * fw + x] = s;
      lo = std::min(lo, s);
      hi = std::max(hi, s);
    }
  const double pos = std::max(hi, 1e-12), neg = std::max(-lo, 1e-12);
  const auto norm = [&](double s) { return s >= 0 ? s / pos : s / neg; };  // [-1, 1]
  const auto paint = [&](int x, int y, const Vec3& c) {
    for (int k = 0; k < 3; ++k)
      img.at(x, y, k) = static_cast<std::uint8_t>(std::clamp(c[k], 0.0, 255.0) + 0.5);
  };
  for (int y = 0; y < fh; ++y)
    for (int x = 0; x < fw; ++x) {
      const double s = psi[static_cast<std::size_t>(y) * fw + x];
      // Darker bands every sixth of each side's range; black where the surface crosses.
      const double t = norm(s);
      const double shade = 0.88 + 0.12 * std::cos(2.0 * std::numbers::pi * 6.0 * std::abs(t));
      const Vec3 c = std::abs(s) < 0.5 * step ? Vec3(Vec3::Zero()) : Vec3(shade * diverging(t));
      paint(left + x, top + y, c);
    }

  // Title: which slice; axes: the in-plane coordinates at the field's corners and middle.
  static const char* kAxis[] = {"x", "y", "z"};
  const std::string title = std::string("SDF slice at ") + kAxis[axis] + " = " + number(at) +
                            "  (grid " + kAxis[axis] + " " + number(g.origin[axis]) + " to " +
                            number(g.max_corner()[axis]) + ")";
  draw_text(img, 10, 12, title, kBlack, 2);
  const double u0 = g.origin[ua] - 0.5 * g.voxel, u1 = u0 + g.dims[ua] * g.voxel;
  const double v0 = g.origin[va] - 0.5 * g.voxel, v1 = v0 + g.dims[va] * g.voxel;
  for (int k = 0; k <= 2; ++k) {
    const std::string su = number(u0 + (u1 - u0) * k / 2);
    const int x = left + fw * k / 2;
    fill_rect(img, x, top + fh, x + 1, top + fh + 5, kBlack);
    draw_text(img, std::clamp(x - text_width(su, 2) / 2, 0, img.width - text_width(su, 2)),
              top + fh + 8, su, kText, 2);
    const std::string sv = number(v1 - (v1 - v0) * k / 2);
    const int y = top + fh * k / 2;
    fill_rect(img, left - 5, y, left, y + 1, kBlack);
    draw_text(img, left - 8 - text_width(sv, 2), std::clamp(y - 7, top - 7, top + fh - 14), sv,
              kText, 2);
  }
  draw_text(img, left + fw / 2 - text_width(kAxis[ua], 2) / 2, top + fh + 34, kAxis[ua], kBlack, 2);
  draw_text(img, left - 20, top - 26, kAxis[va], kBlack, 2);

  // Colour bar: the largest psi at the top, the smallest at the bottom, 0 in the middle.
  const int bx = left + fw + 30, bw = 20;
  for (int y = 0; y < bar_h; ++y) {
    const double t = 1.0 - 2.0 * (y + 0.5) / bar_h;
    for (int x = 0; x < bw; ++x) paint(bx + x, top + y, diverging(t));
  }
  fill_rect(img, bx - 3, top + bar_h / 2, bx + bw + 3, top + bar_h / 2 + 1, kBlack);
  for (int k = 0; k <= 4; ++k) {
    const double value = k < 2 ? pos * (1.0 - k / 2.0) : -neg * (k - 2) / 2.0;
    const int y = top + (bar_h - 1) * k / 4;
    fill_rect(img, bx + bw, y, bx + bw + 5, y + 1, kBlack);
    draw_text(img, bx + bw + 8, y - 7, number(value), kText, 2);
  }
  draw_text(img, bx - 10, top - 26, "psi", kBlack, 2);
  draw_text(img, bx - 10, top + bar_h + 54, "blue: inside", kText, 2);
  draw_text(img, bx - 10, top + bar_h + 76, "red: outside", kText, 2);
  return img;
}

void write_slice_png(const std::filesystem::path& path, const Image& image) {
  write_png(path, image);
}

}  // namespace a3syn
