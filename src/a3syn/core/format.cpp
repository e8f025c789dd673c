#include "a3syn/core/format.h"

#include <cstdarg>
#include <cstdio>

namespace a3syn {

std::string format(const char* f, ...) {
  va_list args;
  va_start(args, f);
  va_list again;
  va_copy(again, args);
  const int n = std::vsnprintf(nullptr, 0, f, args);
  va_end(args);
  std::string s;
  if (n > 0) {
    s.resize(static_cast<std::size_t>(n));
    // vsnprintf writes n characters and a terminating NUL, which s.data()[n] has room for.
    std::vsnprintf(s.data(), s.size() + 1, f, again);
  }
  va_end(again);
  return s;
}

}  // namespace a3syn
