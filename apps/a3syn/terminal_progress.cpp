#include "terminal_progress.h"

#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <memory>
#include <string>

namespace a3syn::cli {

ProgressFn terminal_progress(bool quiet, bool force) {
  if (quiet || (!force && !isatty(STDERR_FILENO))) return {};
  struct State {
    int last_percent = -1;
    std::string last_stage;
  };
  auto state = std::make_shared<State>();
  return [state](double fraction, const std::string& stage) {
    const int percent = static_cast<int>(std::lround(fraction * 100.0));
    if (percent == state->last_percent && stage == state->last_stage) return;
    state->last_percent = percent;
    state->last_stage = stage;
    const int width = 30;
    const int filled = percent * width / 100;
    std::fprintf(stderr, "\r%-12s [%.*s%*s] %3d%%", stage.c_str(), filled,
                 "##############################", width - filled, "", percent);
    if (percent >= 100) std::fprintf(stderr, "\n");
    std::fflush(stderr);
  };
}

}  // namespace a3syn::cli
