#include "a3syn/asset/load.h"

#include <algorithm>
#include <cctype>
#include <cstring>

#include "a3syn/asset/assimp_reader.h"
#include "a3syn/asset/gltf_reader.h"
#include "a3syn/core/errors.h"
#include "a3syn/core/file_io.h"

namespace a3syn {

namespace {

std::string lower_extension(const std::filesystem::path& path) {
  std::string ext = path.extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return ext;
}

}  // namespace

RiggedAsset load_asset(const std::filesystem::path& path, const LoadOptions& options) {
  GltfReadOptions gltf;
  gltf.decode_textures = options.decode_textures;
  // The first bytes decide before the extension does: a GLB renamed to .bin is still a GLB.
  const std::string head = read_file_head(path, 64);
  const std::string ext = lower_extension(path);
  if (head.size() >= 4 && std::memcmp(head.data(), "glTF", 4) == 0) return read_gltf(path, gltf);
  if (ext == ".glb" || ext == ".gltf") return read_gltf(path, gltf);
  if (ext == ".fbx" || ext == ".dae" || ext == ".obj" || ext == ".ply")
    return read_with_assimp(path);
  throw InvalidInput(path.string() + ": not a model (" +
                     (ext.empty() ? std::string("no file extension") : "extension '" + ext + "'") +
                     " is not one of .glb .gltf .fbx .dae .obj .ply and the content is not GLB)");
}

}  // namespace a3syn
