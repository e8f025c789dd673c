#include "support/test_paths.h"

#include <unistd.h>

namespace a3syn::test {

std::filesystem::path configured_shared_dir() { return A3SYN_SHARED_DIR; }
std::filesystem::path binary_dir() { return A3SYN_BINARY_DIR; }
std::filesystem::path source_dir() { return A3SYN_SOURCE_DIR; }

const std::string& cli_path() {
  static const std::string path = A3SYN_CLI_PATH;
  return path;
}

std::filesystem::path temp_dir(const std::string& name) {
  const std::filesystem::path d =
      std::filesystem::temp_directory_path() / (name + "_" + std::to_string(::getpid()));
  std::filesystem::remove_all(d);
  std::filesystem::create_directories(d);
  return d;
}

}  // namespace a3syn::test
