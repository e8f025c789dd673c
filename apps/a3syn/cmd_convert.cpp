// a3syn convert IN -o OUT.glb: any supported input to a clean GLB.
#include "a3syn/asset/gltf_writer.h"
#include "a3syn/asset/load.h"
#include "a3syn/core/errors.h"
#include "cli_util.h"

namespace a3syn::cli {

void register_convert(CLI::App& app) {
  auto* cmd =
      app.add_subcommand("convert", "convert glTF/GLB, FBX or COLLADA to a clean GLB (or .gltf)");
  static std::filesystem::path in, out;
  cmd->add_option("IN", in, "input asset")->required();
  cmd->add_option("-o,--output", out, "output .glb or .gltf")->required();
  cmd->callback([] {
    const std::string ext = out.extension().string();
    if (ext != ".glb" && ext != ".gltf")
      throw InvalidInput("-o " + out.string() + ": output must end in .glb or .gltf");
    check_output_differs(out, in);
    const RiggedAsset a = load_asset(in);
    for (const std::string& w : a.warnings) detail("warning: " + w);
    write_gltf(a, out);
    info("wrote " + out.string());
  });
}

}  // namespace a3syn::cli
