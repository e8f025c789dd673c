#include "a3syn/core/png_io.h"

#include "a3syn/core/file_io.h"
#include "a3syn/core/png_codec.h"

namespace a3syn {

Image decode_png(const std::vector<std::uint8_t>& bytes, const std::string& what) {
  PngPixels px = decode_png_bytes(bytes, what);
  Image image(px.width, px.height, px.channels);
  image.data = std::move(px.data);
  return image;
}

std::vector<std::uint8_t> encode_png(const Image& image, PngCompression compression) {
  return encode_png_bytes(image.width, image.height, image.channels, image.data.data(),
                          image.data.size(), compression);
}

Image read_png(const std::filesystem::path& path) {
  return decode_png(read_file_bytes(path), path.string());
}

void write_png(const std::filesystem::path& path, const Image& image, PngCompression compression) {
  const std::vector<std::uint8_t> bytes = encode_png(image, compression);
  write_file_atomic(path, bytes.data(), bytes.size());
}

}  // namespace a3syn
