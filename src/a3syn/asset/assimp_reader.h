#pragma once
// FBX, COLLADA (and OBJ/PLY, for scenes) through assimp into the same RiggedAsset model.
#include <cstdint>
#include <filesystem>
#include <string>
#include <vector>

#include "a3syn/asset/asset.h"
#include "a3syn/asset/assimp_child.h"

namespace a3syn {

//! InvalidInput "<path>: <assimp's reason>" when assimp cannot import the file. The import
//! runs in a child process under `limits` (assimp_child.h): assimp crashing on a malformed
//! file is InvalidInput "assimp crashed reading <path> (signal N)", not a crash of ours.
RiggedAsset read_with_assimp(const std::filesystem::path& path, const ImportLimits& limits = {});

//! The same from bytes in memory (the fuzz target's way in): extension ("obj", "ply", "fbx",
//! "dae") picks the importer as a file name's would; name stands for the file in messages.
//! Files the bytes refer to (textures, .mtl) are not found.
RiggedAsset read_with_assimp_bytes(const std::vector<std::uint8_t>& bytes,
                                   const std::string& extension, const std::string& name,
                                   const ImportLimits& limits = {});

//! What read_with_assimp's child does, in this process: nothing stops assimp's crashes. For
//! the tests that compare the two.
RiggedAsset read_with_assimp_in_process(const std::filesystem::path& path);

}  // namespace a3syn
