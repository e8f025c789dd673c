#pragma once
// printf-style text for messages, notes and reports that show numbers: GCC 12's libstdc++ has
// no std::format, and one helper sized to fit replaces the fixed char buffers each file kept.
#include <string>

namespace a3syn {

//! printf(f, ...) into a string of exactly the length it needs. The compiler checks the
//! arguments against a literal format (-Wformat).
[[gnu::format(printf, 1, 2)]] std::string format(const char* f, ...);

}  // namespace a3syn
