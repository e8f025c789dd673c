#pragma once
// glTF 2.0 reader (.glb, .gltf with external buffers/images and data URIs) into RiggedAsset.
#include <cstdint>
#include <filesystem>
#include <vector>

#include "a3syn/asset/asset.h"

namespace a3syn {

struct GltfReadOptions {
  bool decode_textures = true;  //!< decode base-colour images to RGBA (keeps encoded bytes too)
};

//! Reads a .glb or .gltf file. InvalidInput "<path>: <what is wrong>" for malformed content
//! (truncated GLB, broken JSON, accessor out of range, joint index out of range, ...),
//! IoError for unreadable files (a missing external buffer names that file too).
RiggedAsset read_gltf(const std::filesystem::path& path, const GltfReadOptions& options = {});

//! Same, from bytes in memory; base_dir resolves relative URIs; name is used in messages.
RiggedAsset read_gltf_bytes(const std::vector<std::uint8_t>& bytes,
                            const std::filesystem::path& base_dir, const std::string& name,
                            const GltfReadOptions& options = {});

}  // namespace a3syn
