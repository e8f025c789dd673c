#pragma once
// Brute-force ray casting through pixel centres: the reference the rasterizer must agree with.
#include <limits>
#include <vector>

#include "a3syn/asset/triangle_mesh.h"
#include "a3syn/core/camera.h"

namespace a3syn::test {

struct RayHit {
  int mesh = -1;
  int triangle = -1;
  double depth = std::numeric_limits<double>::infinity();
};

//! Nearest hit with depth > camera.near of the ray through pixel centre (x, y).
inline RayHit brute_force_cast(const std::vector<const TriangleMesh*>& meshes, const Camera& cam,
                               int x, int y) {
  RayHit best;
  const Vec3 o = cam.position();
  const Vec3 d = pixel_ray(cam, x + 0.5, y + 0.5);  // ray parameter = depth
  for (std::size_t m = 0; m < meshes.size(); ++m) {
    const TriangleMesh& mesh = *meshes[m];
    for (std::size_t t = 0; t < mesh.triangles.size(); ++t) {
      const Vec3i& f = mesh.triangles[t];
      const Vec3 a = mesh.vertices[f[0]], e1 = mesh.vertices[f[1]] - a,
                 e2 = mesh.vertices[f[2]] - a;
      const Vec3 p = d.cross(e2);
      const double det = e1.dot(p);
      if (det == 0) continue;
      const double inv = 1 / det;
      const Vec3 s = o - a;
      const double u = s.dot(p) * inv;
      if (u < 0 || u > 1) continue;
      const Vec3 q = s.cross(e1);
      const double v = d.dot(q) * inv;
      if (v < 0 || u + v > 1) continue;
      const double depth = e2.dot(q) * inv;
      if (depth > cam.near && depth < best.depth)
        best = {static_cast<int>(m), static_cast<int>(t), depth};
    }
  }
  return best;
}

}  // namespace a3syn::test
