// a3syn command line. Exit codes: 0 success, 2 bad input, 3 unusable rig, 1 anything else.
#include <cstdio>
#include <exception>

#include "a3syn/core/errors.h"
#include "commands.h"

namespace a3syn::cli {
CommonFlags& common_flags() {
  static CommonFlags flags;
  return flags;
}
}  // namespace a3syn::cli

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
  cli::register_bench(app);
  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForVersion& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    app.exit(e);
    return 2;
  } catch (const InvalidInput& e) {
    std::fprintf(stderr, "a3syn: error: %s\n", e.what());
    return 2;
  } catch (const IoError& e) {
    std::fprintf(stderr, "a3syn: error: %s\n", e.what());
    return 2;
  } catch (const UnusableRig& e) {
    std::fprintf(stderr, "a3syn: unusable rig: %s\n", e.what());
    return 3;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "a3syn: error: %s\n", e.what());
    return 1;
  }
  return 0;
}
