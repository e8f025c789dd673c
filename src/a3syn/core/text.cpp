#include "a3syn/core/text.h"

#include <algorithm>
#include <cmath>
#include <vector>

// stb_easy_font is a header of static functions; not every one is called here.
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wunused-function"
#pragma GCC diagnostic ignored "-Wsign-compare"
#pragma GCC diagnostic ignored "-Wconversion"
#include <stb_easy_font.h>
#pragma GCC diagnostic pop

namespace a3syn {
namespace {

//! The font knows codes 32..126 only.
std::string printable(const std::string& text) {
  std::string s = text;
  for (char& c : s)
    if (c != '\n' && (static_cast<unsigned char>(c) < 32 || static_cast<unsigned char>(c) > 126))
      c = '?';
  return s;
}

}  // namespace

void fill_rect(Image& image, int x0, int y0, int x1, int y1, const Rgb8& color) {
  x0 = std::max(x0, 0);
  y0 = std::max(y0, 0);
  x1 = std::min(x1, image.width);
  y1 = std::min(y1, image.height);
  const int channels = std::min(image.channels, 3);
  for (int y = y0; y < y1; ++y)
    for (int x = x0; x < x1; ++x)
      for (int c = 0; c < channels; ++c) image.at(x, y, c) = color[c];
}

void draw_text(Image& image, int x, int y, const std::string& text, const Rgb8& color, int scale) {
  std::string s = printable(text);
  if (s.empty()) return;
  // About 270 bytes per character (stb_easy_font's own estimate); 16 bytes per vertex.
  std::vector<float> buffer((s.size() + 1) * 400 / sizeof(float));
  const int quads = stb_easy_font_print(0, 0, s.data(), nullptr, buffer.data(),
                                        static_cast<int>(buffer.size() * sizeof(float)));
  for (int q = 0; q < quads; ++q) {
    const float* v = buffer.data() + q * 16;  // 4 vertices of x, y, z, rgba
    const float qx0 = std::min(v[0], v[8]), qx1 = std::max(v[0], v[8]);
    const float qy0 = std::min(v[1], v[9]), qy1 = std::max(v[1], v[9]);
    fill_rect(image, x + static_cast<int>(std::lround(qx0 * scale)),
              y + static_cast<int>(std::lround(qy0 * scale)),
              x + static_cast<int>(std::lround(qx1 * scale)),
              y + static_cast<int>(std::lround(qy1 * scale)), color);
  }
}

int text_width(const std::string& text, int scale) {
  std::string s = printable(text);
  return stb_easy_font_width(s.data()) * scale;
}

int text_height(const std::string& text, int scale) {
  std::string s = printable(text);
  return stb_easy_font_height(s.data()) * scale;
}

}  // namespace a3syn
