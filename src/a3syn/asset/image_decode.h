#pragma once
// Decoding PNG/JPEG (and the other formats stb_image knows) into 8-bit RGBA textures.
#include <cstddef>
#include <cstdint>
#include <string>

#include "a3syn/asset/asset.h"

namespace a3syn {

//! Mime type from the first bytes ("image/png", "image/jpeg", ...) or "" when unknown.
std::string sniff_image_mime(const std::uint8_t* data, std::size_t size);

//! Decodes into out.width/height/rgba (4 channels, rows top to bottom). Returns false and
//! sets error to stb_image's reason when the bytes are not a decodable image.
bool decode_image_rgba(const std::uint8_t* data, std::size_t size, Texture& out, std::string& error);

}  // namespace a3syn
