#include "commands.h"

namespace a3syn::cli {

void register_sdf(CLI::App& /*app*/) {}

}  // namespace a3syn::cli
