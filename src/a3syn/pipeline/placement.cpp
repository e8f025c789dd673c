#include "a3syn/pipeline/placement.h"

#include "a3syn/core/bounding_box.h"
#include "a3syn/core/errors.h"
#include "a3syn/core/format.h"

namespace a3syn {
namespace {

std::string xyz(const Vec3& v) { return format("%.3g,%.3g,%.3g", v.x(), v.y(), v.z()); }

}  // namespace

Similarity place_object(const std::vector<Vec3>& rest, const PlacementOptions& o) {
  if (rest.empty()) throw InvalidInput("placement: the object has no vertices");
  const BoundingBox own = bounding_box(rest);
  double scale = 1.0;
  if (o.size) {
    if (!(*o.size > 0)) throw InvalidInput("--size must be positive (metres, longest side)");
    if (!(own.longest_side() > 0)) throw InvalidInput("placement: the object has no extent");
    scale = *o.size / own.longest_side();
  }
  Similarity T = Similarity::from_yaw(scale, o.yaw_deg, Vec3::Zero());
  BoundingBox turned;
  for (const Vec3& p : rest) turned.extend(T.apply(p));
  const Vec3 bottom((turned.lo.x() + turned.hi.x()) / 2, turned.lo.y(),
                    (turned.lo.z() + turned.hi.z()) / 2);
  T.translation = o.location - bottom;
  return T;
}

PlacementCheck check_placement(const std::vector<Vec3>& placed, const TriangleMesh& scene,
                               const Vec3& location, const std::string& flag, double ratio,
                               double margin) {
  PlacementCheck out;
  const BoundingBox s = bounding_box(scene.vertices);
  const double slack = margin * s.longest_side();
  for (int k = 0; k < 3; ++k)
    if (location[k] < s.lo[k] - slack || location[k] > s.hi[k] + slack)
      throw InvalidInput(flag + " " + xyz(location) + " is outside the scene (its bounds are " +
                         xyz(s.lo) + " to " + xyz(s.hi) + ")");
  if (auto w = size_mismatch(placed, scene.vertices, ratio)) out.warnings.push_back(*w);
  return out;
}

std::optional<std::string> size_mismatch(const std::vector<Vec3>& placed,
                                         const std::vector<Vec3>& scene, double ratio) {
  const double a = bounding_box(placed).longest_side(), b = bounding_box(scene).longest_side();
  if (!(a >= ratio * b || b >= ratio * ratio * a)) return std::nullopt;
  return format(
      "the object (longest side %.3g) and the scene (%.3g) differ in size by %.0fx; check the "
      "units or set --size METRES",
      a, b, a > b ? a / b : b / a);
}

std::string likely_unit(double longest_side) {
  if (longest_side <= 20.0) return "m";
  if (longest_side <= 2000.0) return "cm";
  return "mm";
}

}  // namespace a3syn
