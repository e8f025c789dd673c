#include "a3syn/render/camera_ring.h"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <string>

#include "a3syn/core/bounding_box.h"
#include "a3syn/core/errors.h"

namespace a3syn {
namespace {
double rad(double deg) { return deg * std::numbers::pi / 180.0; }
}  // namespace

BoundingSphere bounding_sphere(const std::vector<Vec3>& points) {
  if (points.empty())
    throw InvalidInput("bounding sphere of an empty point set (the mesh has no vertices)");
  for (const Vec3& p : points)
    if (!p.allFinite()) throw InvalidInput("bounding sphere: a vertex is not finite");
  BoundingSphere s;
  s.center = bounding_box(points).center();
  for (const Vec3& p : points) s.radius = std::max(s.radius, (p - s.center).norm());
  return s;
}

double fitting_distance(const BoundingSphere& sphere, const RingOptions& options) {
  if (options.width <= 0 || options.height <= 0)
    throw InvalidInput("render size must be positive, got " + std::to_string(options.width) + "x" +
                       std::to_string(options.height));
  if (!(options.fov_y_deg > 0 && options.fov_y_deg < 180))
    throw InvalidInput("field of view must be in (0, 180) degrees");
  if (!(options.margin >= 1)) throw InvalidInput("ring margin must be at least 1");
  const double half_y = 0.5 * rad(options.fov_y_deg);
  const double half_x = std::atan(std::tan(half_y) * options.width / options.height);
  const double half = std::min(half_x, half_y);
  return std::max(options.margin * sphere.radius / std::sin(half), 1e-9);
}

Camera orbit_camera(const BoundingSphere& sphere, double azimuth_deg, double elevation_deg,
                    double distance, const RingOptions& options) {
  if (!(distance > sphere.radius))
    throw InvalidInput("camera at distance " + std::to_string(distance) +
                       " from the object's centre is inside its bounding sphere (radius " +
                       std::to_string(sphere.radius) + ")");
  Camera c = camera_from_fov(options.width, options.height, options.fov_y_deg);
  const double az = rad(azimuth_deg), el = rad(elevation_deg);
  const Vec3 dir(std::cos(el) * std::sin(az), std::sin(el), std::cos(el) * std::cos(az));
  look_at(c, sphere.center + distance * dir, sphere.center, Vec3::UnitY());
  // Small enough for a scene wall between camera and object, large enough for precision.
  c.near = 1e-3 * distance;
  return c;
}

std::vector<RingView> camera_ring(const BoundingSphere& sphere, const RingOptions& options) {
  if (options.azimuths <= 0 || options.elevations_deg.empty())
    throw InvalidInput("camera ring needs at least one azimuth and elevation");
  const double d = fitting_distance(sphere, options);
  std::vector<RingView> views;
  views.reserve(options.elevations_deg.size() * options.azimuths);
  for (double el : options.elevations_deg)
    for (int a = 0; a < options.azimuths; ++a) {
      RingView v;
      v.elevation_deg = el;
      v.azimuth_deg = options.azimuth_start_deg + 360.0 * a / options.azimuths;
      v.camera = orbit_camera(sphere, v.azimuth_deg, el, d, options);
      views.push_back(v);
    }
  return views;
}

}  // namespace a3syn
