#pragma once
// sRGB transfer functions and texture sampling. glTF stores base colour textures as sRGB
// bytes and base colour factors / vertex colours as linear values: texels are decoded to
// linear before filtering and multiplying, and shaded colours are encoded back at the end.
#include <cstdint>

#include "a3syn/asset/asset.h"

namespace a3syn {

//! sRGB-encoded value in [0, 1] to linear (IEC 61966-2-1 piecewise curve).
double srgb_to_linear(double encoded);
//! Linear value in [0, 1] (clamped) to sRGB-encoded.
double linear_to_srgb(double linear);
//! Linear value to an 8-bit sRGB byte, rounded to nearest.
std::uint8_t linear_to_srgb8(double linear);
//! 8-bit sRGB byte to linear, from a table.
float srgb8_to_linear(std::uint8_t encoded);

//! Bilinear sample of an RGBA8 texture at glTF texture coordinates (u right, v down, (0, 0)
//! the top-left corner of the image), wrapping (glTF's default REPEAT). RGB decoded from
//! sRGB to linear before filtering; alpha is linear already. White for an empty texture.
Vec4f sample_texture_linear(const Texture& texture, double u, double v);

}  // namespace a3syn
