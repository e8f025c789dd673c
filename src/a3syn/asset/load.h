#pragma once
// One entry point for every supported file: picks the reader by content and extension.
#include <filesystem>

#include "a3syn/asset/asset.h"

namespace a3syn {

//! .glb/.gltf -> glTF reader; .fbx/.dae/.obj/.ply -> assimp. InvalidInput naming the file for
//! an unsupported or unrecognised file ("not a model").
RiggedAsset load_asset(const std::filesystem::path& path);

}  // namespace a3syn
