#pragma once
// Scenes as one world-space triangle set: any file load_asset reads (glTF/GLB, and OBJ, PLY,
// FBX through assimp), every node placed in world space at the rest pose.
#include <filesystem>
#include <string>
#include <vector>

#include "a3syn/asset/triangle_mesh.h"

namespace a3syn {

//! Every mesh instance of the asset at its rest pose (skinned meshes skinned, others riding
//! their node's world matrix), with per-triangle materials.
TriangleMesh scene_mesh_from_asset(const RiggedAsset& asset);

//! Makes a triangle set usable for distances: InvalidInput "<what>: ..." for no triangles,
//! a non-finite vertex or an index out of range; zero-area triangles (repeated or collinear
//! corners, relative to the longest edge) are removed and counted in the return value.
std::size_t clean_scene_mesh(TriangleMesh& mesh, const std::string& what);

//! load_asset + scene_mesh_from_asset + clean_scene_mesh. The loader's warnings and one
//! about removed degenerate triangles are appended to warnings when given.
TriangleMesh load_scene_mesh(const std::filesystem::path& path,
                             std::vector<std::string>* warnings = nullptr);

}  // namespace a3syn
