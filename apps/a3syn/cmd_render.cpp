#include "commands.h"

namespace a3syn::cli {

void register_render(CLI::App& /*app*/) {}

}  // namespace a3syn::cli
