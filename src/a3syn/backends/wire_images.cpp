#include "a3syn/backends/wire_images.h"

#include "a3syn/core/base64.h"
#include "a3syn/core/errors.h"
#include "a3syn/core/png_io.h"

namespace a3syn {

void check_inpaint_request(const InpaintRequest& r) {
  if (r.image.empty()) throw InvalidInput("inpaint request: empty image");
  if (r.mask.width != r.image.width || r.mask.height != r.image.height || r.mask.channels < 1)
    throw InvalidInput("inpaint request: the mask is " + std::to_string(r.mask.width) + "x" +
                       std::to_string(r.mask.height) + ", the image " +
                       std::to_string(r.image.width) + "x" + std::to_string(r.image.height));
  if (r.count < 1) throw InvalidInput("inpaint request: count must be at least 1");
  if (!(r.denoise > 0 && r.denoise <= 1))
    throw InvalidInput("inpaint request: denoise must be in (0, 1], got " +
                       std::to_string(r.denoise));
}

std::vector<std::uint8_t> image_png(const Image& image) { return encode_png(to_rgb(image)); }

std::vector<std::uint8_t> mask_png(const Image& mask) {
  Image bw(mask.width, mask.height, 3);
  for (int y = 0; y < mask.height; ++y)
    for (int x = 0; x < mask.width; ++x) {
      const std::uint8_t v = mask.at(x, y, 0) >= 128 ? 255 : 0;
      for (int c = 0; c < 3; ++c) bw.at(x, y, c) = v;
    }
  return encode_png(bw);
}

std::string base64_of(const std::vector<std::uint8_t>& bytes) {
  return encode_base64(bytes.data(), bytes.size());
}

Image answer_image(const std::vector<std::uint8_t>& png, int width, int height,
                   const std::string& endpoint, int status) {
  Image image;
  try {
    image = to_rgb(decode_png(png, "image from " + endpoint));
  } catch (const InvalidInput& e) {
    throw BackendError(endpoint, status,
                       std::string("the answer is not a usable PNG: ") + e.what());
  }
  if (image.width != width || image.height != height)
    throw BackendError(endpoint, status,
                       "the server returned a " + std::to_string(image.width) + "x" +
                           std::to_string(image.height) + " image for a " + std::to_string(width) +
                           "x" + std::to_string(height) +
                           " request; make the graph or server keep the input size");
  return image;
}

Image answer_image_base64(const std::string& text, int width, int height,
                          const std::string& endpoint, int status) {
  std::string_view b64 = text;
  if (b64.rfind("data:", 0) == 0) {
    const auto comma = b64.find(',');
    b64 = comma == std::string_view::npos ? std::string_view{} : b64.substr(comma + 1);
  }
  std::vector<std::uint8_t> bytes;
  if (!decode_base64(b64, bytes) || bytes.empty())
    throw BackendError(endpoint, status, "an image in the answer is not valid base64");
  return answer_image(bytes, width, height, endpoint, status);
}

}  // namespace a3syn
