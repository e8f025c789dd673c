#pragma once
// Base64 (RFC 4648, standard alphabet) decoding for glTF data URIs.
#include <cstdint>
#include <string_view>
#include <vector>

namespace a3syn {

//! Decodes base64 text; padding '=' is optional and ASCII whitespace is skipped.
//! Returns false (out unspecified) on a character outside the alphabet or a dangling
//! single symbol at the end.
bool decode_base64(std::string_view text, std::vector<std::uint8_t>& out);

}  // namespace a3syn
