#pragma once
// The terminal's progress bar: libraries report through a3syn::ProgressFn, the CLI draws.
#include "a3syn/core/progress.h"

namespace a3syn::cli {

//! A progress callback that draws a one-line bar on stderr (only when stderr is a terminal
//! or force is set); quiet returns an empty callback.
ProgressFn terminal_progress(bool quiet, bool force = false);

}  // namespace a3syn::cli
