#pragma once
// PNG encoding and decoding through libpng's simplified API (8 bits per channel).
#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include "a3syn/core/image.h"
#include "a3syn/core/png_codec.h"

namespace a3syn {

//! Decodes PNG bytes; grey, grey+alpha, RGB and RGBA keep their channel count, palettes
//! become RGB(A), 16-bit files are reduced to 8 bits. InvalidInput naming `what` on bad data.
Image decode_png(const std::vector<std::uint8_t>& bytes, const std::string& what = "PNG data");

//! Encodes an image of 1 to 4 channels. InvalidInput for an empty image.
std::vector<std::uint8_t> encode_png(const Image& image,
                                     PngCompression compression = PngCompression::Compact);

//! Reads a PNG file (IoError when it cannot be read, InvalidInput when it is not a PNG).
Image read_png(const std::filesystem::path& path);

//! Writes a PNG file atomically (the file appears complete or not at all).
void write_png(const std::filesystem::path& path, const Image& image,
               PngCompression compression = PngCompression::Compact);

}  // namespace a3syn
