#pragma once
// Locating ../shared for tests; tests that need it skip with a visible reason when absent.
#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>

namespace a3syn::test {

inline std::filesystem::path shared_dir() {
  if (const char* env = std::getenv("A3SYN_SHARED")) return env;
  return A3SYN_SHARED_DIR;
}

inline bool shared_available() { return std::filesystem::exists(shared_dir() / "docs" / "DESIGN.md"); }

inline std::filesystem::path binary_dir() { return A3SYN_BINARY_DIR; }
inline std::filesystem::path source_dir() { return A3SYN_SOURCE_DIR; }

}  // namespace a3syn::test

//! Skips the current test, with the reason, when ../shared is not there.
#define A3SYN_REQUIRE_SHARED()                                                             \
  do {                                                                                     \
    if (!::a3syn::test::shared_available())                                                \
      GTEST_SKIP() << "shared data not found at " << ::a3syn::test::shared_dir()           \
                   << " (set A3SYN_SHARED or place ../shared beside the checkout)";        \
  } while (0)
