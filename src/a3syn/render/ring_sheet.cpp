#include "a3syn/render/ring_sheet.h"

#include <algorithm>
#include <cmath>
#include <string>

#include "a3syn/core/errors.h"
#include "a3syn/core/text.h"

namespace a3syn {
namespace {

const Rgb8 kBlack{0, 0, 0}, kText{40, 40, 40}, kStage1{220, 30, 30}, kStage2{30, 90, 220};

std::string degrees(double d) { return std::to_string(static_cast<int>(std::lround(d))); }

void frame(Image& img, int x, int y, int w, int h, const Rgb8& c, int t) {
  fill_rect(img, x - t, y - t, x + w + t, y, c);
  fill_rect(img, x - t, y + h, x + w + t, y + h + t, c);
  fill_rect(img, x - t, y, x, y + h, c);
  fill_rect(img, x + w, y, x + w + t, y + h, c);
}

}  // namespace

Image ring_sheet(const std::vector<Image>& thumbs, const std::vector<RingView>& views, int columns,
                 int stage1, const std::vector<int>& stage2) {
  if (thumbs.empty() || thumbs.size() != views.size() || columns <= 0)
    throw InvalidInput("ring sheet: need one thumbnail per view and at least one column");
  const int tw = thumbs[0].width, th = thumbs[0].height;
  for (const Image& t : thumbs)
    if (t.width != tw || t.height != th || t.channels != 3)
      throw InvalidInput("ring sheet: thumbnails must be RGB of one size");
  const int rows = (static_cast<int>(thumbs.size()) + columns - 1) / columns;
  const int gap = 8, left = 130, top = 60, legend = 40;
  const int scale = tw >= 96 ? 2 : 1;
  Image img(left + columns * (tw + gap), top + rows * (th + gap) + legend, 3, 255);
  draw_text(img, 10, 8, "camera ring: rows = elevation, columns = azimuth (degrees)", kBlack, 2);
  draw_text(img, 10, top - 22, "elev \\ azim", kText, scale);
  for (std::size_t i = 0; i < thumbs.size(); ++i) {
    const int r = static_cast<int>(i) / columns, c = static_cast<int>(i) % columns;
    const int x = left + c * (tw + gap), y = top + r * (th + gap);
    for (int yy = 0; yy < th; ++yy)
      for (int xx = 0; xx < tw; ++xx)
        for (int k = 0; k < 3; ++k) img.at(x + xx, y + yy, k) = thumbs[i].at(xx, yy, k);
    if (r == 0) {
      const std::string az = degrees(views[i].azimuth_deg);
      draw_text(img, x + tw / 2 - text_width(az, scale) / 2, top - 22, az, kText, scale);
    }
    if (c == 0) {
      const std::string el = degrees(views[i].elevation_deg);
      draw_text(img, left - 14 - text_width(el, scale), y + th / 2 - 6 * scale, el, kText, scale);
    }
  }
  const auto at = [&](int i, int& x, int& y) {
    x = left + (i % columns) * (tw + gap);
    y = top + (i / columns) * (th + gap);
  };
  for (std::size_t k = 0; k < stage2.size(); ++k) {
    const int i = stage2[k];
    if (i < 0 || i >= static_cast<int>(thumbs.size())) continue;
    int x, y;
    at(i, x, y);
    frame(img, x, y, tw, th, kStage2, 3);
    const std::string label = "2." + std::to_string(k + 1);
    fill_rect(img, x, y, x + text_width(label, scale) + 4, y + 12 * scale, kStage2);
    draw_text(img, x + 2, y + 1, label, {255, 255, 255}, scale);
  }
  if (stage1 >= 0 && stage1 < static_cast<int>(thumbs.size())) {
    int x, y;
    at(stage1, x, y);
    frame(img, x, y, tw, th, kStage1, 4);
    fill_rect(img, x, y + th - 12 * scale, x + text_width("1", scale) + 4, y + th, kStage1);
    draw_text(img, x + 2, y + th - 12 * scale + 1, "1", {255, 255, 255}, scale);
  }
  const int ly = top + rows * (th + gap) + 10;
  fill_rect(img, left, ly, left + 20, ly + 14, kStage1);
  draw_text(img, left + 28, ly - 1, "stage-1 view (largest, least occluded)", kText, 2);
  const int lx = left + 60 + text_width("stage-1 view (largest, least occluded)", 2);
  fill_rect(img, lx, ly, lx + 20, ly + 14, kStage2);
  draw_text(img, lx + 28, ly - 1, "stage-2 views, in draw order", kText, 2);
  return img;
}

}  // namespace a3syn
