#include "commands.h"

namespace a3syn::cli {

void register_fit(CLI::App& /*app*/) {}

}  // namespace a3syn::cli
