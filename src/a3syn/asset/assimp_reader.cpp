#include "a3syn/asset/assimp_reader.h"

#include "a3syn/core/errors.h"

namespace a3syn {

// Placeholder until the assimp import lands (same session); load_asset links against it.
RiggedAsset read_with_assimp(const std::filesystem::path& path) {
  throw InvalidInput(path.string() + ": FBX/COLLADA import is not built yet");
}

}  // namespace a3syn
