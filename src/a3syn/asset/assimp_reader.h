#pragma once
// FBX, COLLADA (and OBJ/PLY, for scenes) through assimp into the same RiggedAsset model.
#include <filesystem>

#include "a3syn/asset/asset.h"

namespace a3syn {

//! InvalidInput "<path>: <assimp's reason>" when assimp cannot import the file.
RiggedAsset read_with_assimp(const std::filesystem::path& path);

}  // namespace a3syn
