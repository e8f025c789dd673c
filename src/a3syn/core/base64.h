#pragma once
// Base64 (RFC 4648, standard alphabet): decoding for glTF data URIs, encoding for the images
// the model backends send.
#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

namespace a3syn {

//! Decodes base64 text; padding '=' is optional and ASCII whitespace is skipped.
//! Returns false (out unspecified) on a character outside the alphabet or a dangling
//! single symbol at the end.
bool decode_base64(std::string_view text, std::vector<std::uint8_t>& out);

//! Padded base64 text of the bytes, no line breaks.
std::string encode_base64(const std::uint8_t* data, std::size_t size);

}  // namespace a3syn
