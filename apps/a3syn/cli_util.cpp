#include "cli_util.h"

#include <cctype>
#include <cmath>
#include <cstdlib>
#include <sstream>
#include <system_error>

#include "a3syn/core/errors.h"

namespace a3syn::cli {

void info(const std::string& line) {
  if (!common_flags().quiet) std::fprintf(stderr, "%s\n", line.c_str());
}

void detail(const std::string& line) {
  if (common_flags().verbose > 0 && !common_flags().quiet)
    std::fprintf(stderr, "%s\n", line.c_str());
}

std::vector<double> parse_numbers(const std::string& text, std::size_t n, const std::string& flag) {
  std::vector<double> v;
  std::stringstream ss(text);
  std::string item;
  const auto bad = [&] {
    return InvalidInput(flag + " '" + text + "': expected " + std::to_string(n) +
                        " comma-separated numbers");
  };
  while (std::getline(ss, item, ',')) {
    try {
      std::size_t used = 0;
      v.push_back(std::stod(item, &used));
      // NaN and inf would reach 8-bit colours and camera angles as undefined values.
      if (used != item.size() || !std::isfinite(v.back())) throw bad();
    } catch (const std::exception&) {
      throw bad();
    }
  }
  if (v.size() != n) throw bad();
  return v;
}

void check_output_differs(const std::filesystem::path& out, const std::filesystem::path& in) {
  std::error_code ec;
  if (std::filesystem::exists(out, ec) && std::filesystem::equivalent(out, in, ec))
    throw InvalidInput(out.string() + ": output would overwrite the input; choose another -o path");
}

CLI::Validator finite_in(double min, double max) {
  return CLI::Validator(
      [min, max](std::string& text) -> std::string {
        double v = 0;
        try {
          std::size_t used = 0;
          v = std::stod(text, &used);
          if (used != text.size()) return "'" + text + "' is not a number";
        } catch (const std::exception&) {
          return "'" + text + "' is not a number";
        }
        if (!std::isfinite(v) || v < min || v > max)
          return "'" + text + "' is outside " + CLI::detail::to_string(min) + " to " +
                 CLI::detail::to_string(max);
        return {};
      },
      "FINITE in [" + CLI::detail::to_string(min) + ", " + CLI::detail::to_string(max) + "]");
}

void require_extension(const std::filesystem::path& path, const std::string& ext,
                       const std::string& flag) {
  std::string got = path.extension().string();
  for (char& c : got) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  if (got != ext)
    throw InvalidInput(flag + " " + path.string() + ": this output is written as " + ext.substr(1) +
                       "; give a name ending in " + ext);
}

std::filesystem::path three_js_dir() {
  if (const char* env = std::getenv("A3SYN_THREE_DIR"); env && *env) return env;
  return std::filesystem::path(A3SYN_SOURCE_DIR) / "tools" / "viewer" / "node_modules" / "three";
}

}  // namespace a3syn::cli
