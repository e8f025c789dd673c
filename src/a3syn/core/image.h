#pragma once
// A plain 8-bit image: what the rasterizer's layers, the masks and the PNG files exchange.
#include <cstdint>
#include <vector>

namespace a3syn {

//! width * height pixels of `channels` interleaved 8-bit values (1 grey/mask, 3 RGB, 4 RGBA),
//! rows top to bottom. Masks are one channel, 255 = set (white = repaint).
struct Image {
  int width = 0;
  int height = 0;
  int channels = 0;
  std::vector<std::uint8_t> data;  //!< width * height * channels

  Image() = default;
  //! InvalidInput for a negative size or a channel count outside 1..4.
  Image(int width, int height, int channels, std::uint8_t fill = 0);

  bool empty() const { return width == 0 || height == 0; }
  std::size_t pixel_count() const { return static_cast<std::size_t>(width) * height; }
  std::uint8_t& at(int x, int y, int c = 0) {
    return data[(static_cast<std::size_t>(y) * width + x) * channels + c];
  }
  std::uint8_t at(int x, int y, int c = 0) const {
    return data[(static_cast<std::size_t>(y) * width + x) * channels + c];
  }
};

//! Averages factor x factor blocks (in the stored 8-bit values; masks and previews).
//! InvalidInput unless factor >= 1 divides both sides.
Image downsample_box(const Image& image, int factor);

//! Copies src into dst with its top-left corner at (x0, y0); parts outside dst are dropped.
//! InvalidInput when the channel counts differ.
void paste(Image& dst, const Image& src, int x0, int y0);

//! Grey images as RGB (each value repeated); RGB images unchanged; RGBA drops alpha.
Image to_rgb(const Image& image);

}  // namespace a3syn
