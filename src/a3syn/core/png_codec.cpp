#include "a3syn/core/png_codec.h"

#include <png.h>

#include <cstring>

#include "a3syn/core/errors.h"

namespace a3syn {

namespace {

png_uint_32 format_of(int channels) {
  switch (channels) {
    case 1:
      return PNG_FORMAT_GRAY;
    case 2:
      return PNG_FORMAT_GA;
    case 3:
      return PNG_FORMAT_RGB;
    default:
      return PNG_FORMAT_RGBA;
  }
}

}  // namespace

std::vector<std::uint8_t> encode_png_bytes(int width, int height, int channels,
                                           const std::uint8_t* data, std::size_t size,
                                           PngCompression compression) {
  if (width <= 0 || height <= 0) throw InvalidInput("cannot encode an empty image as PNG");
  if (channels < 1 || channels > 4 ||
      size != static_cast<std::size_t>(width) * height * static_cast<std::size_t>(channels))
    throw InvalidInput("image of " + std::to_string(width) + "x" + std::to_string(height) + "x" +
                       std::to_string(channels) + " does not match its " + std::to_string(size) +
                       " bytes");
  // libpng's simplified API: no setjmp/longjmp in our code.
  png_image png;
  std::memset(&png, 0, sizeof png);
  png.version = PNG_IMAGE_VERSION;
  png.width = static_cast<png_uint_32>(width);
  png.height = static_cast<png_uint_32>(height);
  png.format = format_of(channels);
  if (compression == PngCompression::Fast) png.flags |= PNG_IMAGE_FLAG_FAST;
  // One pass into a buffer of the worst-case size (png_image_write_get_memory_size would
  // compress the whole image once more just to measure it).
  png_alloc_size_t bytes = PNG_IMAGE_PNG_SIZE_MAX(png);
  std::vector<std::uint8_t> out(bytes);
  if (!png_image_write_to_memory(&png, out.data(), &bytes, 0, data, 0, nullptr))
    throw InvalidInput(std::string("PNG encoding failed: ") + png.message);
  out.resize(bytes);
  return out;
}

PngPixels decode_png_bytes(const std::vector<std::uint8_t>& bytes, const std::string& what) {
  png_image png;
  std::memset(&png, 0, sizeof png);
  png.version = PNG_IMAGE_VERSION;
  if (bytes.size() < 8 || png_sig_cmp(bytes.data(), 0, 8) != 0)
    throw InvalidInput(what + ": not a PNG file");
  if (!png_image_begin_read_from_memory(&png, bytes.data(), bytes.size()))
    throw InvalidInput(what + ": invalid PNG: " + png.message);
  const bool color = png.format & PNG_FORMAT_FLAG_COLOR;
  const bool alpha = png.format & PNG_FORMAT_FLAG_ALPHA;
  PngPixels out;
  out.channels = (color ? 3 : 1) + (alpha ? 1 : 0);
  if (png.width == 0 || png.height == 0 || png.width > (1u << 16) || png.height > (1u << 16)) {
    png_image_free(&png);
    throw InvalidInput(what + ": PNG size " + std::to_string(png.width) + "x" +
                       std::to_string(png.height) + " is out of range");
  }
  png.format = format_of(out.channels);
  out.width = static_cast<int>(png.width);
  out.height = static_cast<int>(png.height);
  out.data.resize(static_cast<std::size_t>(out.width) * out.height * out.channels);
  if (!png_image_finish_read(&png, nullptr, out.data.data(), 0, nullptr))
    throw InvalidInput(what + ": invalid PNG: " + png.message);
  return out;
}

}  // namespace a3syn
