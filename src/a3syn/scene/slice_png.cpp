#include "a3syn/scene/slice_png.h"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <string>
#include <vector>

#include "a3syn/core/errors.h"
#include "a3syn/core/format.h"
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

std::string number(double v) { return format("%.3g", std::abs(v) < 1e-12 ? 0.0 : v); }

void paint(Image& img, int x, int y, const Vec3& c) {
  for (int k = 0; k < 3; ++k)
    img.at(x, y, k) = static_cast<std::uint8_t>(std::lround(std::clamp(c[k], 0.0, 255.0)));
}

// Where things go: the slice's image axes (u to the right, v up), the field's size in pixels
// and the margins around it.
struct SliceLayout {
  int axis = 0, ua = 0, va = 0, scale = 0;
  int fw = 0, fh = 0, bar_h = 0;
  int left = 100, top = 70, right = 160, bottom = 104;
  double step = 0;  //!< world units per pixel
};

SliceLayout slice_layout(const SdfGrid& g, int axis, int scale) {
  SliceLayout l;
  l.axis = axis;
  // x slice -> (z, y), y slice -> (x, z), z slice -> (x, y).
  l.ua = axis == 0 ? 2 : 0;
  l.va = axis == 1 ? 2 : 1;
  // Big enough to read: the longer side at least 384 px unless the shorter reaches 256.
  l.scale = std::max(2, scale);
  while (std::max(g.dims[l.ua], g.dims[l.va]) * l.scale < 512 &&
         std::min(g.dims[l.ua], g.dims[l.va]) * l.scale < 256)
    ++l.scale;
  l.fw = g.dims[l.ua] * l.scale;
  l.fh = g.dims[l.va] * l.scale;
  l.bar_h = std::max(l.fh, 240);  // the colour bar keeps its labels apart
  l.step = g.voxel / l.scale;
  return l;
}

// psi at every pixel of the slice, row-major from the top; lo and hi its range (and 0).
std::vector<double> sample_slice(const SceneSdf& sdf, const SliceLayout& l, double at, double& lo,
                                 double& hi) {
  const SdfGrid& g = sdf.grid();
  std::vector<double> psi(static_cast<std::size_t>(l.fw) * l.fh);
  lo = 0, hi = 0;
  for (int y = 0; y < l.fh; ++y)
    for (int x = 0; x < l.fw; ++x) {
      Vec3 p;
      p[l.axis] = at;
      p[l.ua] = g.origin[l.ua] + (x + 0.5) * l.step - 0.5 * g.voxel;
      p[l.va] = g.origin[l.va] + (l.fh - 1 - y + 0.5) * l.step - 0.5 * g.voxel;
      const double s = sdf.sample(p);
      psi[static_cast<std::size_t>(y) * l.fw + x] = s;
      lo = std::min(lo, s);
      hi = std::max(hi, s);
    }
  return psi;
}

// The field, each sign over its full half of the map: psi / pos above 0, psi / neg below.
void draw_field(Image& img, const SliceLayout& l, const std::vector<double>& psi, double pos,
                double neg) {
  for (int y = 0; y < l.fh; ++y)
    for (int x = 0; x < l.fw; ++x) {
      const double s = psi[static_cast<std::size_t>(y) * l.fw + x];
      // Darker bands every sixth of each side's range; black where the surface crosses.
      const double t = s >= 0 ? s / pos : s / neg;  // [-1, 1]
      const double shade = 0.88 + 0.12 * std::cos(2.0 * std::numbers::pi * 6.0 * std::abs(t));
      const Vec3 c = std::abs(s) < 0.5 * l.step ? Vec3(Vec3::Zero()) : Vec3(shade * diverging(t));
      paint(img, l.left + x, l.top + y, c);
    }
}

// Title: which slice; axes: the in-plane coordinates at the field's corners and middle.
void draw_slice_axes(Image& img, const SdfGrid& g, const SliceLayout& l, double at) {
  static const char* kAxis[] = {"x", "y", "z"};
  const int left = l.left, top = l.top, fw = l.fw, fh = l.fh, ua = l.ua, va = l.va;
  const std::string title = std::string("SDF slice at ") + kAxis[l.axis] + " = " + number(at) +
                            "  (grid " + kAxis[l.axis] + " " + number(g.origin[l.axis]) + " to " +
                            number(g.max_corner()[l.axis]) + ")";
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
}

// Colour bar: the largest psi at the top, the smallest at the bottom, 0 in the middle.
void draw_colour_bar(Image& img, const SliceLayout& l, double pos, double neg) {
  const int top = l.top, bar_h = l.bar_h;
  const int bx = l.left + l.fw + 30, bw = 20;
  for (int y = 0; y < bar_h; ++y) {
    const double t = 1.0 - 2.0 * (y + 0.5) / bar_h;
    for (int x = 0; x < bw; ++x) paint(img, bx + x, top + y, diverging(t));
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
}

}  // namespace

Image sdf_slice_image(const SceneSdf& sdf, int axis, double at, int scale) {
  if (axis < 0 || axis > 2) throw InvalidInput("slice axis must be x, y or z");
  const SdfGrid& g = sdf.grid();
  const SliceLayout l = slice_layout(g, axis, scale);
  Image img(std::max(l.left + l.fw + l.right, 620), l.top + l.bar_h + l.bottom, 3, 255);
  // Samples first: each sign gets the full half of the map (a two-slope diverging norm), so a
  // thin solid's inside reads as clearly as the wide space around it.
  double lo = 0, hi = 0;
  const std::vector<double> psi = sample_slice(sdf, l, at, lo, hi);
  const double pos = std::max(hi, 1e-12), neg = std::max(-lo, 1e-12);
  draw_field(img, l, psi, pos, neg);
  draw_slice_axes(img, g, l, at);
  draw_colour_bar(img, l, pos, neg);
  return img;
}

void write_slice_png(const std::filesystem::path& path, const Image& image) {
  write_png(path, image);
}

}  // namespace a3syn
