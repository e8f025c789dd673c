#pragma once
// FBX, COLLADA (and OBJ/PLY, for scenes) through assimp into the same RiggedAsset model.
#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include "a3syn/asset/asset.h"

namespace a3syn {

//! InvalidInput "<path>: <assimp's reason>" when assimp cannot import the file.
RiggedAsset read_with_assimp(const std::filesystem::path& path);

//! The same from bytes in memory (the fuzz target's way in): extension ("obj", "ply", "fbx",
//! "dae") picks the importer as a file name's would; name stands for the file in messages.
//! Files the bytes refer to (textures, .mtl) are not found.
RiggedAsset read_with_assimp_bytes(const std::vector<std::uint8_t>& bytes,
                                   const std::string& extension, const std::string& name);

}  // namespace a3syn
