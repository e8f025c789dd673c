#include "a3syn/core/bounding_box.h"

namespace a3syn {

BoundingBox bounding_box(std::span<const Vec3> points) {
  BoundingBox b;
  for (const Vec3& p : points) b.extend(p);
  return b;
}

double bbox_diagonal(const std::vector<Vec3>& points) { return bounding_box(points).diagonal(); }

}  // namespace a3syn
