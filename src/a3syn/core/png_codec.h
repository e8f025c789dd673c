#pragma once
// PNG bytes <-> raw 8-bit pixels, the one libpng wrapper of the project (textures the glTF
// writer embeds, render images, SDF slices). Pixels are rows top to bottom, interleaved.
#include <cstdint>
#include <string>
#include <vector>

namespace a3syn {

struct PngPixels {
  int width = 0;
  int height = 0;
  int channels = 0;                //!< 1 grey, 2 grey+alpha, 3 RGB, 4 RGBA
  std::vector<std::uint8_t> data;  //!< width * height * channels
};

//! How hard the encoder compresses. Compact: libpng's defaults (adaptive filters, zlib level
//! 6), for files that are kept and shipped (textures). Fast: no filter, zlib level 3
//! (libpng's PNG_IMAGE_FLAG_FAST), for the many intermediate views a run writes; files are
//! larger and encoding is several times faster.
enum class PngCompression { Compact, Fast };

//! PNG file bytes of width x height pixels with 1..4 channels. InvalidInput when the sizes do
//! not match the buffer or libpng refuses.
std::vector<std::uint8_t> encode_png_bytes(int width, int height, int channels,
                                           const std::uint8_t* data, std::size_t size,
                                           PngCompression compression = PngCompression::Compact);

//! Pixels of PNG file bytes, in the file's own channel count (palette expanded to RGB(A)).
//! InvalidInput "<what>: ..." for data that is not a valid PNG or is larger than 65536 a side.
PngPixels decode_png_bytes(const std::vector<std::uint8_t>& bytes, const std::string& what);

}  // namespace a3syn
