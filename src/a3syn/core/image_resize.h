#pragma once
// Resampling an image to another size (learned models take fixed input sizes).
#include "a3syn/core/image.h"

namespace a3syn {

//! Bilinear resampling to width x height with pixel centres aligned (half-pixel convention;
//! no antialiasing, so a large reduction should go through downsample_box first).
//! InvalidInput for an empty image or a size below 1.
Image resize_bilinear(const Image& image, int width, int height);

}  // namespace a3syn
