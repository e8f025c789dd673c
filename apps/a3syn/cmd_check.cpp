#include "commands.h"

namespace a3syn::cli {

void register_check(CLI::App& /*app*/) {}

}  // namespace a3syn::cli
