#include "a3syn/asset/load.h"

#include <algorithm>
#include <cctype>
#include <cstring>
#include <fstream>

#include "a3syn/asset/assimp_reader.h"
#include "a3syn/asset/gltf_reader.h"
#include "a3syn/core/errors.h"

namespace a3syn {

namespace {

std::string lower_extension(const std::filesystem::path& path) {
  std::string ext = path.extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return ext;
}

// The first bytes decide before the extension does: a GLB renamed to .bin is still a GLB.
std::string head_bytes(const std::filesystem::path& path, std::size_t n) {
  std::ifstream in(path, std::ios::binary);
  std::string head(n, '\0');
  in.read(head.data(), static_cast<std::streamsize>(n));
  head.resize(static_cast<std::size_t>(std::max<std::streamsize>(in.gcount(), 0)));
  return head;
}

}  // namespace

RiggedAsset load_asset(const std::filesystem::path& path, const LoadOptions& options) {
  GltfReadOptions gltf;
  gltf.decode_textures = options.decode_textures;
  std::error_code ec;
  if (!std::filesystem::exists(path, ec)) throw IoError(path.string() + ": file not found");
  if (std::filesystem::is_directory(path, ec))
    throw InvalidInput(path.string() + ": not a model (it is a directory)");
  // Reading a FIFO or a device would block or never end.
  if (!std::filesystem::is_regular_file(path, ec))
    throw InvalidInput(path.string() + ": not a regular file (a pipe, socket or device)");
  const std::string head = head_bytes(path, 64);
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
