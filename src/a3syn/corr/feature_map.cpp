#include "a3syn/corr/feature_map.h"

#include <algorithm>
#include <cmath>
#include <string>

#include "a3syn/core/errors.h"

namespace a3syn {

std::vector<FeatureMap> FeatureExtractor::extract_batch(const std::vector<const Image*>& images,
                                                        const std::vector<const Image*>& masks) {
  if (images.size() != masks.size())
    throw InvalidInput(name() + " features: " + std::to_string(images.size()) + " images and " +
                       std::to_string(masks.size()) + " masks");
  std::vector<FeatureMap> out;
  for (std::size_t k = 0; k < images.size(); ++k) {
    if (!images[k])
      throw InvalidInput(name() + " features: image " + std::to_string(k) + " is null");
    out.push_back(extract(*images[k], masks[k]));
  }
  return out;
}

Vec2 cell_center(const FeatureMap& m, int i, int j) {
  return {(i + 0.5) * m.cell_x, (j + 0.5) * m.cell_y};
}

void cell_of(const FeatureMap& m, const Vec2& p, int& i, int& j) {
  i = std::clamp(static_cast<int>(std::floor(p.x() / m.cell_x)), 0, std::max(m.width - 1, 0));
  j = std::clamp(static_cast<int>(std::floor(p.y() / m.cell_y)), 0, std::max(m.height - 1, 0));
}

}  // namespace a3syn
