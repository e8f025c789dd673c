#pragma once
// What a fuzz target counts as a finding: a sanitizer report, a crash, a hang (libFuzzer's
// -timeout) or an exception that is not one of a3syn's own (core/errors.h). A library's
// exception escaping a reader means the CLI would print that library's text and exit 1
// instead of naming the file and exiting 2, so it is a finding too.
#include <cstddef>
#include <cstdint>
#include <string>

#include "a3syn/core/errors.h"

namespace a3syn::fuzz {

template <typename F>
int run_one(F&& f) {
  try {
    f();
  } catch (const InvalidInput&) {
  } catch (const IoError&) {
  } catch (const UnusableRig&) {
  }
  return 0;
}

inline std::string text(const std::uint8_t* data, std::size_t size) {
  return std::string(reinterpret_cast<const char*>(data), size);
}

}  // namespace a3syn::fuzz
