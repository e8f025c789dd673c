#pragma once
// One entry point for every supported file: picks the reader by content and extension.
#include <filesystem>

#include "a3syn/asset/asset.h"

namespace a3syn {

struct LoadOptions {
  //! Decode base-colour images to RGBA. Geometry-only work (the scene SDF) turns this off:
  //! decoding is most of the load time of a textured scene.
  bool decode_textures = true;
};

//! .glb/.gltf -> glTF reader; .fbx/.dae/.obj/.ply -> assimp. InvalidInput naming the file for
//! an unsupported or unrecognised file ("not a model").
RiggedAsset load_asset(const std::filesystem::path& path, const LoadOptions& options = {});

}  // namespace a3syn
