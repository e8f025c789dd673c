#include "a3syn/bench/synthetic_targets.h"

#include <cmath>
#include <numbers>

namespace a3syn {

std::vector<int> visible_vertices(const Camera& camera, const std::vector<Vec3>& vertices,
                                  const std::vector<Vec3i>& triangles,
                                  const VisibilityOptions& options) {
  TriangleMesh mesh;
  mesh.vertices = vertices;
  mesh.triangles = triangles;
  mesh.triangle_material.assign(triangles.size(), -1);
  const std::vector<std::uint8_t> seen =
      vertex_visibility(vertices, rasterize({&mesh}, camera), camera, options);
  std::vector<int> out;
  for (std::size_t v = 0; v < seen.size(); ++v)
    if (seen[v]) out.push_back(static_cast<int>(v));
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
