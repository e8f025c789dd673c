#pragma once
// Long library work reports progress through a callback; only the CLI draws it.
#include <functional>
#include <string>

namespace a3syn {

//! fraction in [0, 1]; stage names the work ("sdf", "render ring").
using ProgressFn = std::function<void(double fraction, const std::string& stage)>;

//! A progress callback that draws a one-line bar on stderr (only when stderr is a terminal
//! or force is set); quiet returns an empty callback.
ProgressFn terminal_progress(bool quiet, bool force = false);

}  // namespace a3syn
