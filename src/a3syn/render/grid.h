#pragma once
// The grid prior of stage 2: four views tiled 2x2 into one image (row-major: 0 1 / 2 3),
// denoised together, then cut apart again. Contact sheets for people use the same tiling.
#include <array>
#include <cstdint>
#include <vector>

#include "a3syn/core/image.h"

namespace a3syn {

//! Four images (or masks) of one size and channel count into one of twice the size.
//! InvalidInput when they differ or are empty.
Image tile_2x2(const std::array<Image, 4>& images);

//! The inverse of tile_2x2. InvalidInput for odd sides or an empty image.
std::array<Image, 4> untile_2x2(const Image& grid);

//! Equal-size images in rows of `columns`, row-major, gaps filled with `background`.
Image contact_sheet(const std::vector<Image>& images, int columns, std::uint8_t background = 255);

}  // namespace a3syn
