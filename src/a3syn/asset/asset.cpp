#include "a3syn/asset/asset.h"

namespace a3syn {

int RiggedAsset::find_clip(const std::string& name) const {
  for (std::size_t i = 0; i < clips.size(); ++i)
    if (clips[i].name == name) return static_cast<int>(i);
  return -1;
}

}  // namespace a3syn
