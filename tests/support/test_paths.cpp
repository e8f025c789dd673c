#include "support/test_paths.h"

namespace a3syn::test {

std::filesystem::path configured_shared_dir() { return A3SYN_SHARED_DIR; }
std::filesystem::path binary_dir() { return A3SYN_BINARY_DIR; }
std::filesystem::path source_dir() { return A3SYN_SOURCE_DIR; }

const std::string& cli_path() {
  static const std::string path = A3SYN_CLI_PATH;
  return path;
}

}  // namespace a3syn::test
