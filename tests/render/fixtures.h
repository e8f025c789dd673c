#pragma once
// Meshes for the render tests, built in code.
#include <random>

#include "a3syn/asset/triangle_mesh.h"
#include "a3syn/core/random_vec.h"

namespace a3syn::test {

//! Quad with corners a, b, c, d (in order around it), uvs (0,0) (1,0) (1,1) (0,1).
inline TriangleMesh make_quad(const Vec3& a, const Vec3& b, const Vec3& c, const Vec3& d) {
  TriangleMesh m;
  m.vertices = {a, b, c, d};
  m.uvs = {Vec2(0, 0), Vec2(1, 0), Vec2(1, 1), Vec2(0, 1)};
  m.triangles = {Vec3i(0, 1, 2), Vec3i(0, 2, 3)};
  m.triangle_material = {-1, -1};
  return m;
}

//! Closed axis-aligned box, outward-facing triangles.
inline TriangleMesh make_box_mesh(const Vec3& lo, const Vec3& hi) {
  TriangleMesh m;
  for (int i = 0; i < 8; ++i)
    m.vertices.emplace_back(i & 1 ? hi.x() : lo.x(), i & 2 ? hi.y() : lo.y(),
                            i & 4 ? hi.z() : lo.z());
  const int q[6][4] = {{0, 2, 3, 1}, {4, 5, 7, 6}, {0, 1, 5, 4},
                       {2, 6, 7, 3}, {0, 4, 6, 2}, {1, 3, 7, 5}};
  for (const auto& f : q) {
    m.triangles.emplace_back(f[0], f[1], f[2]);
    m.triangles.emplace_back(f[0], f[2], f[3]);
  }
  m.triangle_material.assign(m.triangles.size(), -1);
  return m;
}

//! A UV sphere (closed), radius r around c.
inline TriangleMesh make_sphere_mesh(const Vec3& c, double r, int rings = 16, int segments = 32) {
  TriangleMesh m;
  for (int i = 0; i <= rings; ++i) {
    const double th = 3.141592653589793 * i / rings;
    for (int j = 0; j < segments; ++j) {
      const double ph = 2 * 3.141592653589793 * j / segments;
      m.vertices.push_back(
          c + r * Vec3(std::sin(th) * std::cos(ph), std::cos(th), std::sin(th) * std::sin(ph)));
    }
  }
  for (int i = 0; i < rings; ++i)
    for (int j = 0; j < segments; ++j) {
      const int a = i * segments + j, b = i * segments + (j + 1) % segments;
      const int c2 = a + segments, d = b + segments;
      m.triangles.emplace_back(a, b, d);
      m.triangles.emplace_back(a, d, c2);
    }
  m.triangle_material.assign(m.triangles.size(), -1);
  return m;
}

//! n random triangles in the box [lo, hi], each with sides up to `size`.
inline TriangleMesh make_random_triangles(int n, const Vec3& lo, const Vec3& hi, double size,
                                          unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(0, 1), s(-size, size);
  TriangleMesh m;
  for (int i = 0; i < n; ++i) {
    const Vec3 p = lo + random_vec3(u, rng).cwiseProduct(hi - lo);
    const int b = static_cast<int>(m.vertices.size());
    m.vertices.push_back(p);
    m.vertices.push_back(p + random_vec3(s, rng));
    m.vertices.push_back(p + random_vec3(s, rng));
    m.triangles.emplace_back(b, b + 1, b + 2);
  }
  m.triangle_material.assign(m.triangles.size(), -1);
  return m;
}

}  // namespace a3syn::test
