// a3syn check ASSET [--json]: the rig checks; exit 3 when any is FAIL.
#include <iostream>
#include <nlohmann/json.hpp>

#include "a3syn/asset/load.h"
#include "a3syn/core/errors.h"
#include "a3syn/core/file_io.h"
#include "a3syn/rig/degrees_of_freedom.h"
#include "a3syn/rig/rig_checks.h"
#include "cli_util.h"
#include "load_object.h"

namespace a3syn::cli {

void register_check(CLI::App& app) {
  auto* cmd = app.add_subcommand(
      "check", "verify a rig: weights, joints, hierarchy, bind pose (exit 3 on FAIL)");
  static std::filesystem::path path;
  static bool json = false;
  cmd->add_option("ASSET", path, "glTF/GLB, FBX or COLLADA file")->required();
  cmd->add_flag("--json", json, "print JSON instead of text");
  cmd->callback([] {
    // A file the loader refuses is a FAIL line like any other finding, not an early exit:
    // the report names every problem found.
    RiggedAsset a;
    std::vector<CheckResult> results;
    bool loaded = false;
    require_regular_file(path);  // nothing to check (missing, a directory, a FIFO): exit 2
    try {
      a = load_asset_logged(path);
      loaded = true;
    } catch (const std::exception& e) {
      results.push_back({"load", CheckStatus::Fail, e.what()});
    }
    if (loaded) {
      results.push_back({"load", a.warnings.empty() ? CheckStatus::Pass : CheckStatus::Warn,
                         a.warnings.empty()
                             ? std::string("read without findings")
                             : std::to_string(a.warnings.size()) +
                                   " loader warning(s): " + a.warnings.front() +
                                   (a.warnings.size() > 1 ? " (and more, see inspect)" : "")});
      const std::vector<CheckResult> rig = check_rig(a);
      results.insert(results.end(), rig.begin(), rig.end());
    }
    std::vector<std::string> dof;
    if (!any_failed(results)) dof = describe(a, degrees_of_freedom(a));
    if (json) {
      nlohmann::json j = to_json(results);
      j["file"] = path.string();
      j["degrees_of_freedom"] = dof;
      std::cout << j.dump(1) << "\n";
    } else {
      std::cout << path.string() << "\n";
      for (const CheckResult& r : results)
        std::cout << "  " << to_string(r.status) << "  " << r.name << ": " << r.message << "\n";
      for (const std::string& line : dof) std::cout << "  DOF   " << line << "\n";
    }
    if (any_failed(results)) {
      int fails = 0;
      for (const CheckResult& r : results) fails += r.status == CheckStatus::Fail;
      throw UnusableRig(path.string() + ": " + std::to_string(fails) + " check(s) failed");
    }
  });
}

}  // namespace a3syn::cli
