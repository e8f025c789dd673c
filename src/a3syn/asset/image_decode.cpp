#include "a3syn/asset/image_decode.h"

#include <climits>
#include <cstring>

// The one translation unit of a3syn that compiles stb_image; reading from memory only.
#define STB_IMAGE_IMPLEMENTATION
#define STBI_NO_STDIO
#define STBI_FAILURE_USERMSG
#include <stb_image.h>

namespace a3syn {

std::string sniff_image_mime(const std::uint8_t* d, std::size_t n) {
  if (n >= 8 && std::memcmp(d, "\x89PNG\r\n\x1a\n", 8) == 0) return "image/png";
  if (n >= 3 && d[0] == 0xFF && d[1] == 0xD8 && d[2] == 0xFF) return "image/jpeg";
  if (n >= 12 && std::memcmp(d, "RIFF", 4) == 0 && std::memcmp(d + 8, "WEBP", 4) == 0)
    return "image/webp";
  if (n >= 6 && (std::memcmp(d, "GIF87a", 6) == 0 || std::memcmp(d, "GIF89a", 6) == 0))
    return "image/gif";
  if (n >= 2 && d[0] == 'B' && d[1] == 'M') return "image/bmp";
  return "";
}

bool decode_image_rgba(const std::uint8_t* data, std::size_t size, Texture& out,
                       std::string& error) {
  if (size == 0 || size > static_cast<std::size_t>(INT_MAX)) {
    error = size == 0 ? "empty image" : "image larger than 2 GiB";
    return false;
  }
  int w = 0, h = 0, channels = 0;
  stbi_uc* pixels = stbi_load_from_memory(data, static_cast<int>(size), &w, &h, &channels, 4);
  if (!pixels) {
    const char* reason = stbi_failure_reason();
    error = reason ? reason : "unknown image format";
    return false;
  }
  out.width = w;
  out.height = h;
  out.rgba =
      share_bytes({pixels, pixels + static_cast<std::size_t>(w) * static_cast<std::size_t>(h) * 4});
  stbi_image_free(pixels);
  return true;
}

}  // namespace a3syn
