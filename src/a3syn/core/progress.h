#pragma once
// Long library work reports progress through a callback; only the CLI draws it
// (apps/a3syn/terminal_progress.h).
#include <functional>
#include <string>

namespace a3syn {

//! fraction in [0, 1]; stage names the work ("sdf", "render ring").
using ProgressFn = std::function<void(double fraction, const std::string& stage)>;

}  // namespace a3syn
