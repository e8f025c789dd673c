#pragma once
// Images on the wire, shared by the HTTP backends: what a request sends (RGB PNG, the mask as
// an opaque black/white PNG, white = repaint) and how an answer's images are checked.
#include <cstdint>
#include <string>
#include <vector>

#include "a3syn/core/image.h"
#include "a3syn/pipeline/model_backends.h"

namespace a3syn {

//! InvalidInput unless the image is non-empty, the mask has its size, count >= 1 and
//! 0 < denoise <= 1.
void check_inpaint_request(const InpaintRequest& request);

//! The request image as RGB PNG bytes.
std::vector<std::uint8_t> image_png(const Image& image);
//! A one-channel mask (255 = repaint; >= 128 counts as set) as an opaque RGB PNG, white where
//! the model repaints: what LoadImageMask (channel red) and /sdapi/v1/img2img expect.
std::vector<std::uint8_t> mask_png(const Image& mask);

std::string base64_of(const std::vector<std::uint8_t>& bytes);

//! An answer's PNG (or other 8-bit PNG) as RGB of exactly width x height; BackendError
//! naming the endpoint when it does not decode or has another size.
Image answer_image(const std::vector<std::uint8_t>& png, int width, int height,
                   const std::string& endpoint, int status);
//! The same for base64 text, with or without a "data:image/png;base64," prefix.
Image answer_image_base64(const std::string& text, int width, int height,
                          const std::string& endpoint, int status);

}  // namespace a3syn
