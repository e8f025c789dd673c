#include "a3syn/render/grid.h"

#include <string>

#include "a3syn/core/errors.h"

namespace a3syn {

Image contact_sheet(const std::vector<Image>& images, int columns, std::uint8_t background) {
  if (images.empty()) throw InvalidInput("contact sheet of no images");
  if (columns < 1) throw InvalidInput("contact sheet needs at least one column");
  const Image& first = images[0];
  if (first.empty()) throw InvalidInput("contact sheet of empty images");
  for (const Image& im : images)
    if (im.width != first.width || im.height != first.height || im.channels != first.channels)
      throw InvalidInput("images to tile differ in size or channels (" + std::to_string(im.width) + "x" +
                         std::to_string(im.height) + "x" + std::to_string(im.channels) + " vs " +
                         std::to_string(first.width) + "x" + std::to_string(first.height) + "x" +
                         std::to_string(first.channels) + ")");
  const int n = static_cast<int>(images.size());
  const int cols = std::min(columns, n), rows = (n + cols - 1) / cols;
  Image sheet(cols * first.width, rows * first.height, first.channels, background);
  for (int i = 0; i < n; ++i) paste(sheet, images[i], (i % cols) * first.width, (i / cols) * first.height);
  return sheet;
}

Image tile_2x2(const std::array<Image, 4>& images) {
  return contact_sheet(std::vector<Image>(images.begin(), images.end()), 2);
}

std::array<Image, 4> untile_2x2(const Image& grid) {
  if (grid.empty() || grid.width % 2 != 0 || grid.height % 2 != 0)
    throw InvalidInput("untile_2x2 needs a non-empty image with even sides, got " + std::to_string(grid.width) + "x" +
                       std::to_string(grid.height));
  const int w = grid.width / 2, h = grid.height / 2;
  std::array<Image, 4> out;
  for (int i = 0; i < 4; ++i) {
    out[i] = Image(w, h, grid.channels);
    paste(out[i], grid, -(i % 2) * w, -(i / 2) * h);
  }
  return out;
}

}  // namespace a3syn
