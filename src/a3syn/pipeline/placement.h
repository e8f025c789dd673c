#pragma once
// Dropping the rest-pose object into the scene: its bounding box's bottom centre at the
// location p, turned by a yaw about +Y, scaled so its longest side is `size` metres (or kept at
// its own size), i.e. placement = translation + R_y(yaw) * scale * x (DESIGN.md 7).
#include <optional>
#include <string>
#include <vector>

#include "a3syn/asset/triangle_mesh.h"
#include "a3syn/rig/pose.h"

namespace a3syn {

struct PlacementOptions {
  Vec3 location = Vec3::Zero();
  std::optional<double> size;  //!< longest side in metres; none = the asset's own size
  double yaw_deg = 0.0;
};

//! \param rest #V rest-pose world vertices of the asset. InvalidInput for no vertices or a
//! size that is not positive.
Similarity place_object(const std::vector<Vec3>& rest, const PlacementOptions& options);

struct PlacementCheck {
  std::vector<std::string> warnings;
};

//! The warning of check_placement about sizes alone (no location needed): the object `ratio`
//! times larger than the scene or more, or ratio^2 times smaller; none when they agree.
std::optional<std::string> size_mismatch(const std::vector<Vec3>& placed,
                                         const std::vector<Vec3>& scene, double ratio = 10.0);

//! The unit a file's longest side most likely is in, for a3syn's objects (animals, robots,
//! furniture: 5 cm to 20 m): "m" up to 20, "cm" up to 2000 (KhronosFox: 176), "mm" beyond.
std::string likely_unit(double longest_side);

//! Sanity of an object placed in a scene: InvalidInput when the location lies outside the
//! scene's bounding box (more than `margin` times the scene's longest side away in any axis;
//! `flag` names what set it); a warning when the object is `ratio` times larger than the
//! scene or more (wrong units: centimetres read as metres), or ratio^2 times smaller (a scene
//! is naturally ten or twenty times its objects' size).
PlacementCheck check_placement(const std::vector<Vec3>& placed, const TriangleMesh& scene,
                               const Vec3& location, const std::string& flag, double ratio = 10.0,
                               double margin = 0.05);

}  // namespace a3syn
