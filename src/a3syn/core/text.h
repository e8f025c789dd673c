#pragma once
// Text in pictures for people (plot titles, axis labels, legends, ring and slice labels): the
// public-domain stb_easy_font (libstb-dev) builds glyphs from rectangles, so no font file is
// needed at run time. One font unit is one pixel at scale 1; a line is about 12 units high.
#include <array>
#include <cstdint>
#include <string>

#include "a3syn/core/image.h"

namespace a3syn {

using Rgb8 = std::array<std::uint8_t, 3>;

//! Draws text (ASCII; other bytes show as '?', '\n' starts a line) with its top-left corner
//! at (x, y), `scale` pixels per font unit, clipped to the image. Grey images take the
//! colour's first channel; alpha is left alone.
void draw_text(Image& image, int x, int y, const std::string& text, const Rgb8& color,
               int scale = 1);

//! Size in pixels of what draw_text draws.
int text_width(const std::string& text, int scale = 1);
int text_height(const std::string& text, int scale = 1);

//! Fills the rectangle [x0, x1) x [y0, y1), clipped.
void fill_rect(Image& image, int x0, int y0, int x1, int y1, const Rgb8& color);

}  // namespace a3syn
