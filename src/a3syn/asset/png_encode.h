#pragma once
// PNG encoding of decoded textures (the glTF writer embeds images that have no original bytes).
#include <cstdint>
#include <vector>

namespace a3syn {

//! 8-bit RGBA PNG bytes of an image; rgba is width * height * 4, rows top to bottom.
//! InvalidInput when the sizes do not match, IoError when libpng fails.
std::vector<std::uint8_t> encode_png_rgba(int width, int height,
                                          const std::vector<std::uint8_t>& rgba);

}  // namespace a3syn
