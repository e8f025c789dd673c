#include "commands.h"

namespace a3syn::cli {

void register_bench_speed_fit(CLI::App& /*speed*/) {}

}  // namespace a3syn::cli
