#pragma once
// Loading the rigged asset a command works on, with a -v line saying what was read.
#include <chrono>
#include <filesystem>
#include <string>

#include "a3syn/asset/load.h"
#include "a3syn/core/format.h"
#include "a3syn/examples/example_quadruped.h"
#include "cli_util.h"

namespace a3syn::cli {

//! load_asset, and with -v one line: the file, its counts and the time it took.
inline RiggedAsset load_asset_logged(const std::filesystem::path& path) {
  const auto t0 = std::chrono::steady_clock::now();
  RiggedAsset a = load_asset(path);
  std::size_t vertices = 0;
  for (const Mesh& m : a.meshes)
    for (const Primitive& p : m.primitives) vertices += p.positions.size();
  detail(
      "loaded " + path.string() +
      format(": %zu nodes, %zu meshes (%zu vertices), %zu skins, %zu clips, %zu warnings, %.3f s",
             a.nodes.size(), a.meshes.size(), vertices, a.skins.size(), a.clips.size(),
             a.warnings.size(),
             std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count()));
  return a;
}

//! The rigged asset at path; "example" is the built-in procedural quadruped.
inline RiggedAsset load_object(const std::string& path) {
  return path == "example" ? make_example_quadruped() : load_asset_logged(path);
}

}  // namespace a3syn::cli
