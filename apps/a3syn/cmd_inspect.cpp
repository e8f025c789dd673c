#include "commands.h"

namespace a3syn::cli {

void register_inspect(CLI::App& /*app*/) {}

}  // namespace a3syn::cli
