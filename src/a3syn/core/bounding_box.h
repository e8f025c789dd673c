#pragma once
// Axis-aligned bounding boxes of point sets.
#include <limits>
#include <span>
#include <vector>

#include "a3syn/core/math.h"

namespace a3syn {

struct BoundingBox {
  Vec3 lo = Vec3::Constant(std::numeric_limits<double>::infinity());
  Vec3 hi = Vec3::Constant(-std::numeric_limits<double>::infinity());

  bool empty() const { return !(lo.array() <= hi.array()).all(); }
  void extend(const Vec3& p) {
    lo = lo.cwiseMin(p);
    hi = hi.cwiseMax(p);
  }
  Vec3 center() const { return 0.5 * (lo + hi); }
  Vec3 size() const { return hi - lo; }  //!< only meaningful when not empty
  double diagonal() const { return empty() ? 0.0 : (hi - lo).norm(); }
  //! The body length of DESIGN.md: the longest side (0 when empty).
  double longest_side() const { return empty() ? 0.0 : (hi - lo).maxCoeff(); }
};

//! Box of the points (empty() for none).
BoundingBox bounding_box(std::span<const Vec3> points);

//! Diagonal length of the points' box (0 for fewer than two points).
double bbox_diagonal(const std::vector<Vec3>& points);

}  // namespace a3syn
