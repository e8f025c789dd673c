#pragma once
// --translate BONE,... and --no-translate: the degrees-of-freedom flags of fit and bench fit.
#include <CLI/CLI.hpp>

#include "a3syn/rig/degrees_of_freedom.h"

namespace a3syn::cli {

inline void add_dof_flags(CLI::App* cmd, DegreesOfFreedomOptions& o) {
  auto* t = cmd->add_option("--translate", o.translate_bones,
                            "exactly these bones (comma-separated names) get a translation "
                            "(default: those the rig's clips translate, and weighted extra "
                            "skeleton roots)")
                ->delimiter(',');
  cmd->add_flag("--no-translate{false}", o.translate, "rotations only, as in the paper")
      ->excludes(t);
}

}  // namespace a3syn::cli
