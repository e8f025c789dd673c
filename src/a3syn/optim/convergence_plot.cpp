#include "a3syn/optim/convergence_plot.h"

#include <algorithm>
#include <cmath>
#include <functional>
#include <numeric>
#include <string>

#include "a3syn/core/errors.h"
#include "a3syn/core/format.h"
#include "a3syn/core/text.h"

namespace a3syn {

namespace {

const Rgb8 kBlack{0, 0, 0}, kGrid{225, 225, 225}, kFaint{200, 200, 200}, kText{40, 40, 40};

struct Canvas {
  Image& img;
  void put(int x, int y, const Rgb8& c) {
    if (x < 0 || y < 0 || x >= img.width || y >= img.height) return;
    for (int k = 0; k < 3; ++k) img.at(x, y, k) = c[k];
  }
  void line(double x0, double y0, double x1, double y1, const Rgb8& c, int thick = 1) {
    const int n = static_cast<int>(std::ceil(std::max(std::abs(x1 - x0), std::abs(y1 - y0)))) + 1;
    for (int i = 0; i <= n; ++i) {
      const double t = static_cast<double>(i) / n;
      const int x = static_cast<int>(std::lround(x0 + t * (x1 - x0)));
      const int y = static_cast<int>(std::lround(y0 + t * (y1 - y0)));
      for (int d = 0; d < thick; ++d) put(x, y + d - thick / 2, c);
    }
  }
};

//! Distinct colours for the legend's bones (Tableau 10, readable on white).
const Rgb8 kPalette[] = {{31, 119, 180},  {255, 127, 14}, {44, 160, 44},   {214, 39, 40},
                         {148, 103, 189}, {140, 86, 75},  {227, 119, 194}, {127, 127, 127},
                         {188, 189, 34},  {23, 190, 207}};

std::string fmt(double v) { return format(std::abs(v) >= 10 || v == 0 ? "%.0f" : "%.1f", v); }

//! One panel: a frame at [x0, x1] x [y0, y1] in pixels with data ranges and axis titles.
struct Panel {
  int x0, y0, x1, y1;
  double step_max, lo, hi;
  double x_px(double s) const { return x0 + (x1 - x0) * s / step_max; }
  double y_px(double v) const { return y1 - (y1 - y0) * (v - lo) / (hi - lo); }
};

void frame(Image& img, Canvas& cv, const Panel& p, const std::string& y_title,
           const std::function<std::string(double)>& y_label, int y_ticks) {
  for (int k = 0; k <= y_ticks; ++k) {
    const double v = p.lo + (p.hi - p.lo) * k / y_ticks;
    cv.line(p.x0, p.y_px(v), p.x1, p.y_px(v), kGrid);
    const std::string s = y_label(v);
    draw_text(img, p.x0 - 8 - text_width(s, 2), static_cast<int>(p.y_px(v)) - 7, s, kText, 2);
  }
  for (int k = 0; k <= 4; ++k) {
    const double s = p.step_max * k / 4;
    cv.line(p.x_px(s), p.y1, p.x_px(s), p.y1 + 5, kBlack);
    const std::string t = fmt(std::round(s));
    draw_text(img, static_cast<int>(p.x_px(s)) - text_width(t, 2) / 2, p.y1 + 10, t, kText, 2);
  }
  cv.line(p.x0, p.y1, p.x1, p.y1, kBlack);
  cv.line(p.x0, p.y0, p.x0, p.y1, kBlack);
  draw_text(img, (p.x0 + p.x1) / 2 - text_width("step", 2) / 2, p.y1 + 34, "step", kBlack, 2);
  draw_text(img, p.x0 - 40, p.y0 - 50, y_title, kBlack, 2);
}

// The phases' dashed lines over a panel, with their labels above its top edge (a label that
// would run into the next one is left out; its line still marks the step).
void draw_phases(Image& img, Canvas& cv, const Panel& p, const PlotOptions& o) {
  int free_x = p.x0 - 1000;
  for (const auto& [step, label] : o.phases) {
    if (step < 0 || step > p.step_max) continue;
    const double x = p.x_px(step);
    for (int y = p.y0; y < p.y1; y += 8) cv.line(x, y, x, std::min(y + 3, p.y1), kText);
    const int lx = static_cast<int>(x) + 3;
    if (lx < free_x) continue;
    draw_text(img, lx, p.y0 - 2, label, kText, 1);
    free_x = lx + text_width(label, 1) + 6;
  }
}

// Left panel: the loss terms on a log scale (they span orders of magnitude and L_BC falls
// fastest), each where positive, with a legend of the terms drawn.
void draw_loss_panel(Image& img, Canvas& cv, const std::vector<StepRecord>& log,
                     const PlotOptions& o, int top, int bottom, int split, double step_max) {
  struct Term {
    const char* name;
    double LossTerms::*field;
    Rgb8 colour;
  };
  const Term terms[] = {{"total", &LossTerms::total, kBlack},
                        {"L_BC", &LossTerms::bc, kPalette[0]},
                        {"L_RP", &LossTerms::rp, kPalette[1]},
                        {"L_SDF", &LossTerms::sdf, kPalette[2]}};
  double lo = 1e300, hi = -1e300;
  for (const StepRecord& r : log)
    for (const Term& t : terms)
      if (const double v = r.terms.*t.field; v > 0 && std::isfinite(v)) {
        lo = std::min(lo, std::log10(v));
        hi = std::max(hi, std::log10(v));
      }
  if (lo > hi) lo = hi = 0;
  lo = std::floor(lo);
  hi = std::max(std::ceil(hi), lo + 1);
  lo = std::max(lo, hi - 8);  // eight decades; a term that touches 0 would squash the rest
  const Panel loss{90, top, split - 30, bottom, step_max, lo, hi};
  frame(
      img, cv, loss, "loss (log scale)", [](double v) { return format("1e%.0f", v); },
      static_cast<int>(hi - lo));
  draw_phases(img, cv, loss, o);
  int lx = loss.x0 + 10;
  for (const Term& t : terms) {
    bool any = false;
    for (std::size_t i = 1; i < log.size(); ++i) {
      const double a = log[i - 1].terms.*t.field, b = log[i].terms.*t.field;
      if (!(a > 0 && b > 0 && std::isfinite(a) && std::isfinite(b))) continue;
      cv.line(loss.x_px(log[i - 1].step), loss.y_px(std::max(std::log10(a), lo)),
              loss.x_px(log[i].step), loss.y_px(std::max(std::log10(b), lo)), t.colour, 2);
      any = true;
    }
    if (!any) continue;
    fill_rect(img, lx, top - 22, lx + 14, top - 12, t.colour);
    draw_text(img, lx + 18, top - 24, t.name, kText, 2);
    lx += 28 + text_width(t.name, 2);
  }
}

// Top of the angle axis: four ticks of a round number of degrees covering every angle.
double angle_axis_max(const std::vector<StepRecord>& log) {
  double max_angle = 1e-9;
  for (const StepRecord& r : log)
    for (double a : r.bone_angle_deg) max_angle = std::max(max_angle, a);
  double tick = 1;
  for (double t : {1.0, 2.0, 5.0, 10.0, 15.0, 20.0, 30.0, 45.0, 60.0, 90.0})
    if ((tick = t) * 4 >= max_angle) break;
  if (tick * 4 < max_angle) tick = std::ceil(max_angle / 4 / 90) * 90;
  return 4 * tick;
}

// Bones 0..B-1, the one that moved most from its first angle first (ties keep bone order).
std::vector<std::size_t> bones_by_movement(const std::vector<StepRecord>& log, std::size_t B) {
  std::vector<std::size_t> order(B);
  std::iota(order.begin(), order.end(), 0);
  std::vector<double> movement(B, 0.0);
  for (std::size_t b = 0; b < B; ++b)
    for (const StepRecord& r : log)
      if (b < r.bone_angle_deg.size())
        movement[b] =
            std::max(movement[b], std::abs(r.bone_angle_deg[b] - log.front().bone_angle_deg[b]));
  std::stable_sort(order.begin(), order.end(),
                   [&](std::size_t a, std::size_t b) { return movement[a] > movement[b]; });
  return order;
}

// The legend: the `named` most moved bones with their colours, then a count of the others.
void draw_bone_legend(Image& img, Canvas& cv, const std::vector<std::size_t>& order,
                      std::size_t named, const PlotOptions& o, int legend_x, int top) {
  const std::size_t B = order.size();
  for (std::size_t k = 0; k < named; ++k) {
    const std::size_t b = order[k];
    std::string name = b < o.bone_names.size() && !o.bone_names[b].empty()
                           ? o.bone_names[b]
                           : "bone " + std::to_string(b);
    if (name.size() > 16) name = name.substr(0, 15) + "~";
    const int y = top + 6 + static_cast<int>(k) * 26;
    fill_rect(img, legend_x, y + 2, legend_x + 14, y + 12, kPalette[k]);
    draw_text(img, legend_x + 20, y, name, kText, 2);
  }
  if (B > named) {
    const int y = top + 6 + static_cast<int>(named) * 26;
    cv.line(legend_x, y + 7, legend_x + 14, y + 7, kFaint, 2);
    draw_text(img, legend_x + 20, y, std::to_string(B - named) + " others", kText, 2);
  }
}

// Right panel: every bone's angle, the ones that moved most in colour with their names.
void draw_angle_panel(Image& img, Canvas& cv, const std::vector<StepRecord>& log,
                      const PlotOptions& o, int top, int bottom, int split, double step_max) {
  const std::size_t B = log.front().bone_angle_deg.size();
  const int legend_w = 210;
  const double max_angle = angle_axis_max(log);
  const Panel angles{split + 60, top, o.width - legend_w - 20, bottom, step_max, 0.0, max_angle};
  frame(img, cv, angles, "bone rotation angle (deg)", fmt, 4);
  draw_phases(img, cv, angles, o);
  const std::vector<std::size_t> order = bones_by_movement(log, B);
  const std::size_t named = std::min<std::size_t>(
      B, std::min<std::size_t>(static_cast<std::size_t>(std::max(o.legend_bones, 0)),
                               std::size(kPalette)));
  const auto draw_bone = [&](std::size_t b, const Rgb8& c, int thick) {
    for (std::size_t i = 1; i < log.size(); ++i)
      if (b < log[i].bone_angle_deg.size())
        cv.line(angles.x_px(log[i - 1].step), angles.y_px(log[i - 1].bone_angle_deg[b]),
                angles.x_px(log[i].step), angles.y_px(log[i].bone_angle_deg[b]), c, thick);
  };
  for (std::size_t k = named; k < B; ++k) draw_bone(order[k], kFaint, 1);
  const int legend_x = o.width - legend_w;
  draw_text(img, legend_x, top - 24, "most moved bones", kBlack, 2);
  for (std::size_t k = named; k-- > 0;) draw_bone(order[k], kPalette[k], 2);
  draw_bone_legend(img, cv, order, named, o, legend_x, top);
}

}  // namespace

Image plot_bone_angles(const std::vector<StepRecord>& log, const PlotOptions& o) {
  if (log.empty()) throw InvalidInput("convergence plot: the log is empty");
  Image img(o.width, o.height, 3, 255);
  Canvas cv{img};
  draw_text(img, o.width / 2 - text_width(o.title, 3) / 2, 10, o.title, kBlack, 3);
  const double step_max = std::max(1, log.back().step);
  const int top = 110, bottom = o.height - 60;
  const int split = o.width * 2 / 5;
  draw_loss_panel(img, cv, log, o, top, bottom, split, step_max);
  draw_angle_panel(img, cv, log, o, top, bottom, split, step_max);
  return img;
}

}  // namespace a3syn
