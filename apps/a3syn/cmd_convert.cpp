// a3syn convert IN -o OUT.glb: any supported input to a clean GLB.
#include "a3syn/asset/gltf_writer.h"
#include "a3syn/asset/load.h"
#include "a3syn/core/errors.h"
#include "a3syn/rig/rig_checks.h"
#include "cli_util.h"
#include "load_object.h"

namespace a3syn::cli {

void register_convert(CLI::App& app) {
  auto* cmd =
      app.add_subcommand("convert", "convert glTF/GLB, FBX or COLLADA to a clean GLB (or .gltf)");
  static std::filesystem::path in, out;
  cmd->add_option("IN", in, "input asset")->required();
  cmd->add_option("-o,--output", out, "output .glb or .gltf")->required();
  cmd->callback([] {
    check_outputs({{"-o", out, {".glb", ".gltf"}}}, {in});
    const RiggedAsset a = load_asset_logged(in);
    for (const std::string& w : a.warnings) detail("warning: " + w);
    // The writer keeps only finite positive weights; a rig that `check` FAILs for NaN or
    // infinite weights must not come out looking repaired without a word.
    for (const CheckResult& r : check_rig(a))
      if (r.name == "weights-finite" && r.status == CheckStatus::Fail)
        info("warning: " + in.string() + ": " + r.message +
             "; the output drops them (a3syn check FAILs the input)");
    write_gltf(a, out);
    info("wrote " + out.string());
  });
}

}  // namespace a3syn::cli
