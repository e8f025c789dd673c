#include "commands.h"

namespace a3syn::cli {

void register_bench_speed_raster(CLI::App& /*speed*/) {}

}  // namespace a3syn::cli
