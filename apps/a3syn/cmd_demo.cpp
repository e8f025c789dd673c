#include "commands.h"

namespace a3syn::cli {

void register_demo(CLI::App& /*app*/) {}

}  // namespace a3syn::cli
