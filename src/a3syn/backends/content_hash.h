#pragma once
// SHA-256 (OpenSSL) for the record/replay keys and the fingerprints of graph templates.
#include <string>
#include <string_view>

namespace a3syn {

//! Lower-case hex digest of the bytes.
std::string sha256_hex(std::string_view bytes);

//! Feeds length-prefixed fields into one digest, so ("ab", "c") and ("a", "bc") differ.
class HashBuilder {
 public:
  HashBuilder& add(std::string_view field);
  std::string hex() const { return sha256_hex(buffer_); }

 private:
  std::string buffer_;
};

}  // namespace a3syn
