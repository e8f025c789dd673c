#include "a3syn/core/image.h"

#include <algorithm>
#include <string>

#include "a3syn/core/errors.h"

namespace a3syn {

Image::Image(int w, int h, int c, std::uint8_t fill) : width(w), height(h), channels(c) {
  if (w < 0 || h < 0)
    throw InvalidInput("image size must not be negative, got " + std::to_string(w) + "x" +
                       std::to_string(h));
  if (c < 1 || c > 4) throw InvalidInput("image channels must be 1 to 4, got " + std::to_string(c));
  data.assign(static_cast<std::size_t>(w) * h * c, fill);
}

Image downsample_box(const Image& image, int factor) {
  if (factor < 1 || image.width % factor != 0 || image.height % factor != 0)
    throw InvalidInput("downsample factor " + std::to_string(factor) +
                       " must divide the image size " + std::to_string(image.width) + "x" +
                       std::to_string(image.height));
  if (factor == 1) return image;
  Image out(image.width / factor, image.height / factor, image.channels);
  const int n = factor * factor;
  for (int y = 0; y < out.height; ++y)
    for (int x = 0; x < out.width; ++x)
      for (int c = 0; c < image.channels; ++c) {
        int sum = 0;
        for (int dy = 0; dy < factor; ++dy)
          for (int dx = 0; dx < factor; ++dx) sum += image.at(x * factor + dx, y * factor + dy, c);
        out.at(x, y, c) = static_cast<std::uint8_t>((sum + n / 2) / n);
      }
  return out;
}

void paste(Image& dst, const Image& src, int x0, int y0) {
  if (dst.channels != src.channels)
    throw InvalidInput("cannot paste a " + std::to_string(src.channels) + "-channel image into a " +
                       std::to_string(dst.channels) + "-channel one");
  const int xa = std::max(0, x0), xb = std::min(dst.width, x0 + src.width);
  if (xa >= xb) return;
  for (int y = std::max(0, y0); y < std::min(dst.height, y0 + src.height); ++y)
    std::copy_n(
        &src.data[(static_cast<std::size_t>(y - y0) * src.width + (xa - x0)) * src.channels],
        static_cast<std::size_t>(xb - xa) * src.channels, &dst.at(xa, y));
}

Image to_rgb(const Image& image) {
  if (image.channels == 3) return image;
  Image out(image.width, image.height, 3);
  for (std::size_t i = 0; i < image.pixel_count(); ++i)
    for (int c = 0; c < 3; ++c)
      out.data[i * 3 + c] = image.data[i * image.channels + (image.channels >= 3 ? c : 0)];
  return out;
}

}  // namespace a3syn
