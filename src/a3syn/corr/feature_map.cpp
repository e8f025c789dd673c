#include "a3syn/corr/feature_map.h"

#include <algorithm>
#include <cmath>

namespace a3syn {

Vec2 cell_center(const FeatureMap& m, int i, int j) {
  return {(i + 0.5) * m.cell_x, (j + 0.5) * m.cell_y};
}

void cell_of(const FeatureMap& m, const Vec2& p, int& i, int& j) {
  i = std::clamp(static_cast<int>(std::floor(p.x() / m.cell_x)), 0, std::max(m.width - 1, 0));
  j = std::clamp(static_cast<int>(std::floor(p.y() / m.cell_y)), 0, std::max(m.height - 1, 0));
}

}  // namespace a3syn
