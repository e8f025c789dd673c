#include "a3syn/optim/convergence_plot.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>

#include "a3syn/core/errors.h"

namespace a3syn {

namespace {

// 3x5 digit glyphs, one row per 3 bits (top row first).
constexpr unsigned char kDigits[11][5] = {{7, 5, 5, 5, 7}, {2, 6, 2, 2, 7}, {7, 1, 7, 4, 7},
                                          {7, 1, 7, 1, 7}, {5, 5, 7, 1, 1}, {7, 4, 7, 1, 7},
                                          {7, 4, 7, 5, 7}, {7, 1, 1, 1, 1}, {7, 5, 7, 5, 7},
                                          {7, 5, 7, 1, 7}, {0, 0, 0, 0, 2}};  // last: '.'

struct Canvas {
  Image& img;
  void put(int x, int y, const Vec3& c) {
    if (x < 0 || y < 0 || x >= img.width || y >= img.height) return;
    for (int k = 0; k < 3; ++k)
      img.at(x, y, k) = static_cast<std::uint8_t>(std::clamp(c[k], 0.0, 1.0) * 255 + 0.5);
  }
  void line(double x0, double y0, double x1, double y1, const Vec3& c) {
    const int n = static_cast<int>(std::ceil(std::max(std::abs(x1 - x0), std::abs(y1 - y0)))) + 1;
    for (int i = 0; i <= n; ++i) {
      const double t = static_cast<double>(i) / n;
      put(static_cast<int>(std::lround(x0 + t * (x1 - x0))),
          static_cast<int>(std::lround(y0 + t * (y1 - y0))), c);
    }
  }
  void text(int x, int y, const std::string& s, int scale = 2) {
    for (char ch : s) {
      const int g = ch == '.' ? 10 : (ch >= '0' && ch <= '9' ? ch - '0' : -1);
      if (g >= 0)
        for (int r = 0; r < 5; ++r)
          for (int b = 0; b < 3; ++b)
            if (kDigits[g][r] & (4 >> b))
              for (int dy = 0; dy < scale; ++dy)
                for (int dx = 0; dx < scale; ++dx)
                  put(x + b * scale + dx, y + r * scale + dy, Vec3::Zero());
      x += 4 * scale;
    }
  }
};

Vec3 hue(double h) {
  // Fully saturated, slightly dark colours so lines read on white.
  const double r = std::abs(h * 6 - 3) - 1, g = 2 - std::abs(h * 6 - 2),
               b = 2 - std::abs(h * 6 - 4);
  return 0.85 * Vec3(std::clamp(r, 0.0, 1.0), std::clamp(g, 0.0, 1.0), std::clamp(b, 0.0, 1.0));
}

std::string fmt(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, v >= 10 || v == 0 ? "%.0f" : "%.1f", v);
  return buf;
}

}  // namespace

Image plot_bone_angles(const std::vector<StepRecord>& log, const PlotOptions& o) {
  if (log.empty()) throw InvalidInput("convergence plot: the log is empty");
  Image img(o.width, o.height, 3, 255);
  Canvas cv{img};
  const int left = 60, right = 20, top = 20, bottom = 40;
  const double w = o.width - left - right, h = o.height - top - bottom;
  const double max_step = std::max(1, log.back().step);
  double max_angle = 1e-9;
  for (const StepRecord& r : log)
    for (double a : r.bone_angle_deg) max_angle = std::max(max_angle, a);
  max_angle = std::ceil(max_angle);
  auto X = [&](double s) { return left + w * s / max_step; };
  auto Y = [&](double a) { return top + h * (1.0 - a / max_angle); };
  const Vec3 axis(0, 0, 0), grid(0.88, 0.88, 0.88);
  for (int k = 0; k <= 4; ++k) {
    cv.line(X(0), Y(max_angle * k / 4), X(max_step), Y(max_angle * k / 4), grid);
    cv.text(4, static_cast<int>(Y(max_angle * k / 4)) - 5, fmt(max_angle * k / 4));
    cv.line(X(max_step * k / 4), Y(0), X(max_step * k / 4), Y(0) + 5, axis);
    cv.text(static_cast<int>(X(max_step * k / 4)) - 8, static_cast<int>(Y(0)) + 10,
            fmt(std::round(max_step * k / 4)));
  }
  cv.line(X(0), Y(0), X(max_step), Y(0), axis);
  cv.line(X(0), Y(0), X(0), Y(max_angle), axis);
  const std::size_t B = log.front().bone_angle_deg.size();
  for (std::size_t b = 0; b < B; ++b) {
    const Vec3 c = hue(static_cast<double>(b) / std::max<std::size_t>(B, 1));
    for (std::size_t i = 1; i < log.size(); ++i)
      cv.line(X(log[i - 1].step), Y(log[i - 1].bone_angle_deg[b]), X(log[i].step),
              Y(log[i].bone_angle_deg[b]), c);
  }
  return img;
}

}  // namespace a3syn
