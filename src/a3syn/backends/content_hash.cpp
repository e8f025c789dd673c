#include "a3syn/backends/content_hash.h"
#include "a3syn/core/format.h"

#include <openssl/evp.h>

namespace a3syn {

std::string sha256_hex(std::string_view bytes) {
  unsigned char digest[EVP_MAX_MD_SIZE];
  unsigned int size = 0;
  EVP_Digest(bytes.data(), bytes.size(), digest, &size, EVP_sha256(), nullptr);
  std::string hex;
  for (unsigned int i = 0; i < size; ++i) hex += format("%02x", digest[i]);
  return hex;
}

HashBuilder& HashBuilder::add(std::string_view field) {
  buffer_ += std::to_string(field.size());
  buffer_ += ':';
  buffer_.append(field);
  return *this;
}

}  // namespace a3syn
