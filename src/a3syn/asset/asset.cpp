#include "a3syn/asset/asset.h"

#include <algorithm>

namespace a3syn {

std::size_t morph_target_count(const Mesh& mesh) {
  std::size_t t = 0;
  for (const Primitive& p : mesh.primitives) t = std::max(t, p.targets.size());
  return t;
}

int RiggedAsset::find_clip(const std::string& name) const {
  for (std::size_t i = 0; i < clips.size(); ++i)
    if (clips[i].name == name) return static_cast<int>(i);
  return -1;
}

}  // namespace a3syn
