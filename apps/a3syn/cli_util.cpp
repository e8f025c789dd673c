#include "cli_util.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdlib>
#include <sstream>
#include <system_error>

#include "a3syn/core/errors.h"
#include "a3syn/core/format.h"
#include "a3syn/core/output_batch.h"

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

namespace {

bool has_extension(const std::filesystem::path& path, const std::string& ext) {
  std::string got = path.extension().string();
  for (char& c : got) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return got == ext;
}

}  // namespace

void check_outputs(const std::vector<OutputFlag>& outputs,
                   const std::vector<std::filesystem::path>& inputs) {
  namespace fs = std::filesystem;
  std::vector<std::pair<std::string, fs::path>> seen;  // flag (empty for an input), path
  for (const fs::path& in : inputs)
    if (!in.empty()) seen.emplace_back("", in);
  for (const OutputFlag& o : outputs) {
    if (o.path.empty()) continue;
    if (!o.extensions.empty() &&
        std::none_of(o.extensions.begin(), o.extensions.end(),
                     [&](const std::string& e) { return has_extension(o.path, e); })) {
      std::string names, formats;
      for (const std::string& e : o.extensions) {
        names += names.empty() ? "" : " or ";
        names += e;
        formats += formats.empty() ? "" : " or ";
        formats += e.substr(1);
      }
      throw InvalidInput(format("%s %s: this output is written as %s; give a name ending in %s",
                                o.flag.c_str(), o.path.c_str(), formats.c_str(), names.c_str()));
    }
    check_output_path(o.path, o.flag,
                      o.extensions.empty() ? OutputKind::directory : OutputKind::file);
    std::error_code ec;
    const fs::path canonical = fs::weakly_canonical(o.path, ec);
    for (const auto& [flag, other] : seen) {
      const bool same = flag.empty() ? fs::equivalent(o.path, other, ec)
                                     : canonical == fs::weakly_canonical(other, ec);
      if (!same) continue;
      if (flag.empty())
        throw InvalidInput(format("%s %s: output would overwrite the input; choose another path",
                                  o.flag.c_str(), o.path.c_str()));
      throw InvalidInput(format("%s %s: the same file as %s; give each output its own name",
                                o.flag.c_str(), o.path.c_str(), flag.c_str()));
    }
    seen.emplace_back(o.flag, o.path);
  }
}

std::filesystem::path three_js_dir() {
  if (const char* env = std::getenv("A3SYN_THREE_DIR"); env && *env) return env;
  return std::filesystem::path(A3SYN_SOURCE_DIR) / "tools" / "viewer" / "node_modules" / "three";
}

}  // namespace a3syn::cli
