#include "a3syn/bench/synthetic_targets.h"

#include <cmath>
#include <numbers>

namespace a3syn {

std::vector<Vec3> vertex_normals(const std::vector<Vec3>& vertices,
                                 const std::vector<Vec3i>& triangles) {
  std::vector<Vec3> n(vertices.size(), Vec3::Zero());
  for (const Vec3i& t : triangles) {
    const Vec3 fn = (vertices[t[1]] - vertices[t[0]]).cross(vertices[t[2]] - vertices[t[0]]);
    for (int k = 0; k < 3; ++k) n[t[k]] += fn;
  }
  return n;
}

std::vector<int> facing_vertices(const Camera& camera, const std::vector<Vec3>& vertices,
                                 const std::vector<Vec3i>& triangles) {
  const std::vector<Vec3> n = vertex_normals(vertices, triangles);
  const Vec3 eye = camera.position();
  std::vector<int> out;
  for (std::size_t v = 0; v < vertices.size(); ++v) {
    if (n[v].squaredNorm() > 0.0 && n[v].dot(eye - vertices[v]) <= 0.0) continue;
    double depth = 0.0;
    const Vec2 u = project(camera, vertices[v], &depth);
    if (!(depth > camera.near)) continue;
    if (u.x() < 0 || u.y() < 0 || u.x() >= camera.width || u.y() >= camera.height) continue;
    out.push_back(static_cast<int>(v));
  }
  return out;
}

std::vector<VertexMatch> exact_matches(const Camera& camera, const std::vector<Vec3>& vertices,
                                       const std::vector<int>& visible) {
  std::vector<VertexMatch> out;
  out.reserve(visible.size());
  for (int v : visible) out.push_back({v, project(camera, vertices[v]), 1.0, -1});
  return out;
}

Camera orbit_camera(const Vec3& center, double distance, double azimuth_deg, double elevation_deg,
                    int width, int height, double fov_y_deg) {
  Camera c = camera_from_fov(width, height, fov_y_deg);
  const double az = azimuth_deg * std::numbers::pi / 180.0,
               el = elevation_deg * std::numbers::pi / 180.0;
  const Vec3 dir(std::cos(el) * std::sin(az), std::sin(el), std::cos(el) * std::cos(az));
  look_at(c, center + distance * dir, center);
  return c;
}

}  // namespace a3syn
