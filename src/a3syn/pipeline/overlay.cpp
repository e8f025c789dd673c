#include "a3syn/pipeline/overlay.h"

#include <algorithm>
#include <array>
#include <cmath>

#include "a3syn/core/errors.h"

namespace a3syn {
namespace {

using Rgb = std::array<std::uint8_t, 3>;

void put(Image& img, int x, int y, const Rgb& c) {
  if (x < 0 || y < 0 || x >= img.width || y >= img.height) return;
  for (int k = 0; k < 3; ++k) img.at(x, y, k) = c[k];
}

void disc(Image& img, const Vec2& p, double r, const Rgb& c) {
  const int x0 = static_cast<int>(std::floor(p.x() - r)),
            x1 = static_cast<int>(std::ceil(p.x() + r));
  const int y0 = static_cast<int>(std::floor(p.y() - r)),
            y1 = static_cast<int>(std::ceil(p.y() + r));
  for (int y = y0; y <= y1; ++y)
    for (int x = x0; x <= x1; ++x)
      if ((Vec2(x + 0.5, y + 0.5) - p).squaredNorm() <= r * r) put(img, x, y, c);
}

void line(Image& img, const Vec2& a, const Vec2& b, const Rgb& c) {
  const int n = static_cast<int>(std::ceil((b - a).norm())) + 1;
  for (int i = 0; i <= n; ++i) {
    const Vec2 p = a + (b - a) * (static_cast<double>(i) / n);
    put(img, static_cast<int>(p.x()), static_cast<int>(p.y()), c);
  }
}

}  // namespace

std::array<std::uint8_t, 3> bone_color(int bone) {
  const double h = std::fmod(0.61803398875 * bone, 1.0) * 6.0;
  const double s = 0.85, v = 0.9;
  const int i = static_cast<int>(h);
  const double f = h - i, p = v * (1 - s), q = v * (1 - s * f), t = v * (1 - s * (1 - f));
  double r = v, g = t, b = p;
  switch (i % 6) {
    case 1:
      r = q, g = v, b = p;
      break;
    case 2:
      r = p, g = v, b = t;
      break;
    case 3:
      r = p, g = q, b = v;
      break;
    case 4:
      r = t, g = p, b = v;
      break;
    case 5:
      r = v, g = p, b = q;
      break;
    default:
      break;
  }
  return {static_cast<std::uint8_t>(255 * r), static_cast<std::uint8_t>(255 * g),
          static_cast<std::uint8_t>(255 * b)};
}

Image correspondence_overlay(const Image& render, const Image& proposal,
                             const std::vector<BoneCluster>& clusters,
                             const std::vector<Vec2>& pixels) {
  const Image left = to_rgb(render), right = to_rgb(proposal);
  if (left.width != right.width || left.height != right.height)
    throw InvalidInput("overlay: render and proposal differ in size");
  const int w = left.width;
  Image out(2 * w, left.height, 3, 255);
  paste(out, left, 0, 0);
  paste(out, right, w, 0);
  const double r = std::max(2.0, w / 100.0);
  const Vec2 shift(w, 0);
  for (const BoneCluster& c : clusters) {
    const Rgb col = bone_color(c.bone);
    Vec2 mean = Vec2::Zero();
    for (int v : c.vertices) {
      mean += pixels[v];
      disc(out, pixels[v], 0.6 * r / 2, col);
    }
    if (!c.vertices.empty()) mean /= static_cast<double>(c.vertices.size());
    line(out, mean, c.target + shift, col);
    disc(out, mean, r, col);
    disc(out, c.target + shift, r, col);
  }
  return out;
}

}  // namespace a3syn
