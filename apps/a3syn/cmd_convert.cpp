#include "commands.h"

namespace a3syn::cli {

void register_convert(CLI::App& /*app*/) {}

}  // namespace a3syn::cli
