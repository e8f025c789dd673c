#include "commands.h"

namespace a3syn::cli {

void register_skin(CLI::App& /*app*/) {}

}  // namespace a3syn::cli
