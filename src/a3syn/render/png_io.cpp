#include "a3syn/render/png_io.h"

#include <png.h>

#include <cstring>

#include "a3syn/core/errors.h"
#include "a3syn/core/file_io.h"

namespace a3syn {
namespace {

png_uint_32 format_of(int channels) {
  switch (channels) {
    case 1: return PNG_FORMAT_GRAY;
    case 2: return PNG_FORMAT_GA;
    case 3: return PNG_FORMAT_RGB;
    default: return PNG_FORMAT_RGBA;
  }
}

}  // namespace

Image decode_png(const std::vector<std::uint8_t>& bytes, const std::string& what) {
  png_image png;
  std::memset(&png, 0, sizeof png);
  png.version = PNG_IMAGE_VERSION;
  if (bytes.size() < 8 || png_sig_cmp(bytes.data(), 0, 8) != 0) throw InvalidInput(what + ": not a PNG file");
  if (!png_image_begin_read_from_memory(&png, bytes.data(), bytes.size()))
    throw InvalidInput(what + ": invalid PNG: " + png.message);
  const bool color = png.format & PNG_FORMAT_FLAG_COLOR;
  const bool alpha = png.format & PNG_FORMAT_FLAG_ALPHA;
  const int channels = (color ? 3 : 1) + (alpha ? 1 : 0);
  if (png.width == 0 || png.height == 0 || png.width > (1u << 16) || png.height > (1u << 16)) {
    png_image_free(&png);
    throw InvalidInput(what + ": PNG size " + std::to_string(png.width) + "x" + std::to_string(png.height) +
                       " is out of range");
  }
  png.format = format_of(channels);
  Image image(static_cast<int>(png.width), static_cast<int>(png.height), channels);
  if (!png_image_finish_read(&png, nullptr, image.data.data(), 0, nullptr))
    throw InvalidInput(what + ": invalid PNG: " + png.message);
  return image;
}

std::vector<std::uint8_t> encode_png(const Image& image) {
  if (image.empty()) throw InvalidInput("cannot encode an empty image as PNG");
  if (image.channels < 1 || image.channels > 4 ||
      image.data.size() != image.pixel_count() * static_cast<std::size_t>(image.channels))
    throw InvalidInput("image buffer does not match its size and channel count");
  png_image png;
  std::memset(&png, 0, sizeof png);
  png.version = PNG_IMAGE_VERSION;
  png.width = static_cast<png_uint_32>(image.width);
  png.height = static_cast<png_uint_32>(image.height);
  png.format = format_of(image.channels);
  png_alloc_size_t size = 0;
  if (!png_image_write_get_memory_size(png, size, 0, image.data.data(), 0, nullptr))
    throw InvalidInput(std::string("PNG encoding failed: ") + png.message);
  std::vector<std::uint8_t> out(size);
  if (!png_image_write_to_memory(&png, out.data(), &size, 0, image.data.data(), 0, nullptr))
    throw InvalidInput(std::string("PNG encoding failed: ") + png.message);
  out.resize(size);
  return out;
}

Image read_png(const std::filesystem::path& path) { return decode_png(read_file_bytes(path), path.string()); }

void write_png(const std::filesystem::path& path, const Image& image) {
  const std::vector<std::uint8_t> bytes = encode_png(image);
  write_file_atomic(path, bytes.data(), bytes.size());
}

}  // namespace a3syn
