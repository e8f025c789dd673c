#include "cli_util.h"

#include <system_error>

#include "a3syn/core/errors.h"

namespace a3syn::cli {

void info(const std::string& line) {
  if (!common_flags().quiet) std::fprintf(stderr, "%s\n", line.c_str());
}

void detail(const std::string& line) {
  if (common_flags().verbose > 0 && !common_flags().quiet) std::fprintf(stderr, "%s\n", line.c_str());
}

void check_output_differs(const std::filesystem::path& out, const std::filesystem::path& in) {
  std::error_code ec;
  if (std::filesystem::exists(out, ec) && std::filesystem::equivalent(out, in, ec))
    throw InvalidInput(out.string() + ": output would overwrite the input; choose another -o path");
}

}  // namespace a3syn::cli
