// a3syn command line. Exit codes: 0 success, 2 bad input, 3 unusable rig, 4 waiting for
// proposal images made outside (pose --proposals images), 1 anything else.
#include <cstdio>
#include <exception>
#include <string>

#include "a3syn/core/errors.h"
#include "a3syn/core/format.h"
#include "a3syn/core/temp_cleanup.h"
#include "a3syn/pipeline/proposal_source.h"
#include "commands.h"

namespace a3syn::cli {
CommonFlags& common_flags() {
  static CommonFlags flags;
  return flags;
}
}  // namespace a3syn::cli

namespace {

// Every error is one line: a name from a file may hold a newline, and CLI11's own messages
// span several.
void print_error(const char* kind, const std::string& what) {
  std::string line;
  for (char c : what)
    line += c == '\n' ? std::string(" ") : c == '\r' ? std::string() : std::string(1, c);
  std::fprintf(stderr, "a3syn: %s: %s\n", kind, line.c_str());
}

//! "a3syn frobnicate": name the unknown subcommand instead of "A subcommand is required".
std::string unknown_subcommand(const CLI::App& app, int argc, char** argv) {
  for (int i = 1; i < argc; ++i) {
    const std::string arg = argv[i];
    if (!arg.empty() && arg[0] == '-') continue;
    for (const CLI::App* sub : app.get_subcommands({}))
      if (sub->get_name() == arg) return {};
    std::string names;
    for (const CLI::App* sub : app.get_subcommands({})) {
      if (!names.empty()) names += ", ";
      names += sub->get_name();
    }
    return a3syn::format("unknown subcommand '%s' (subcommands: %s; see a3syn --help)", arg.c_str(),
                         names.c_str());
  }
  return {};
}

}  // namespace

int main(int argc, char** argv) {
  using namespace a3syn;
  CLI::App app{"a3syn: affordance-aware articulation synthesis for rigged objects"};
  app.require_subcommand(1);
  app.set_version_flag("--version", "a3syn 0.1.0");
  auto& flags = cli::common_flags();
  app.add_flag("-q,--quiet", flags.quiet, "print nothing but errors")->configurable(false);
  app.add_flag("-v,--verbose", flags.verbose, "print more (repeat for more)");
  app.fallthrough();
  cli::register_inspect(app);
  cli::register_check(app);
  cli::register_skin(app);
  cli::register_convert(app);
  cli::register_demo(app);
  cli::register_sdf(app);
  cli::register_render(app);
  cli::register_fit(app);
  cli::register_pose(app);
  cli::register_apply(app);
  cli::register_bench(app);
  cli::register_backends(app);
  // A killed command leaves no hidden temporary files (all outputs go through them).
  remove_temp_files_on_signals();
  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForVersion& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    const std::string unknown = unknown_subcommand(app, argc, argv);
    print_error("error", unknown.empty() ? std::string(e.what()) + " (see --help)" : unknown);
    return 2;
  } catch (const InvalidInput& e) {
    print_error("error", e.what());
    return 2;
  } catch (const IoError& e) {
    print_error("error", e.what());
    return 2;
  } catch (const UnusableRig& e) {
    print_error("unusable rig", e.what());
    return 3;
  } catch (const ProposalsPending& e) {
    print_error("waiting", e.what());
    return 4;
  } catch (const std::exception& e) {
    print_error("error", e.what());
    return 1;
  }
  return 0;
}
