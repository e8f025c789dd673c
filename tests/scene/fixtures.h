#pragma once
// Procedural scenes and the brute-force reference the SDF tests compare against.
#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <vector>

#include "a3syn/asset/triangle_mesh.h"
#include "a3syn/scene/triangle_geometry.h"

namespace a3syn::test {

//! Axis-aligned box, outward normals, 12 triangles; without_top drops the +y face (open box).
inline TriangleMesh box_mesh(const Vec3& lo, const Vec3& hi, bool without_top = false) {
  TriangleMesh m;
  for (int i = 0; i < 8; ++i)
    m.vertices.emplace_back((i & 1) ? hi.x() : lo.x(), (i & 2) ? hi.y() : lo.y(),
                            (i & 4) ? hi.z() : lo.z());
  // Quads as (a, b, c, d) counter-clockwise seen from outside.
  const int quads[6][4] = {{0, 4, 6, 2}, {1, 3, 7, 5}, {0, 1, 5, 4},
                           {2, 6, 7, 3}, {0, 2, 3, 1}, {4, 5, 7, 6}};
  for (int q = 0; q < 6; ++q) {
    if (without_top && q == 3) continue;
    m.triangles.emplace_back(quads[q][0], quads[q][1], quads[q][2]);
    m.triangles.emplace_back(quads[q][0], quads[q][2], quads[q][3]);
  }
  m.triangle_material.assign(m.triangles.size(), -1);
  return m;
}

//! Square in the plane y = height, normal +y, split into n x n quads.
inline TriangleMesh plane_mesh(double half, double height = 0.0, int n = 1) {
  TriangleMesh m;
  for (int j = 0; j <= n; ++j)
    for (int i = 0; i <= n; ++i)
      m.vertices.emplace_back(-half + 2 * half * i / n, height, -half + 2 * half * j / n);
  for (int j = 0; j < n; ++j)
    for (int i = 0; i < n; ++i) {
      const int a = j * (n + 1) + i, b = a + 1, c = a + n + 1, d = c + 1;
      // (a, c, d) turns counter-clockwise seen from +y: normal up.
      m.triangles.emplace_back(a, c, d);
      m.triangles.emplace_back(a, d, b);
    }
  m.triangle_material.assign(m.triangles.size(), -1);
  return m;
}

//! Accuracy of the fast winding number (second-order far field, beta 2) the sign tests
//! allow: a point whose exact w is this close to its threshold sits on the rule's sign
//! surface and may get either sign.
constexpr double kWindingTolerance = 0.03;

struct BruteSample {
  double distance = 0;
  double winding = 0;
  //! Sign by the SDF's rule over all triangles tied for nearest: -1 or +1, 0 when the tied
  //! triangles disagree (the rule leaves the choice to the tie-break).
  int sign = 0;
  //! Smallest |w - threshold| over the tied triangles: how decisive the rule is here.
  double margin = std::numeric_limits<double>::infinity();
};

inline double brute_winding(const TriangleMesh& m, const Vec3& p) {
  double s = 0;
  for (const Vec3i& t : m.triangles)
    s += triangle_solid_angle(p, m.vertices[static_cast<std::size_t>(t[0])],
                              m.vertices[static_cast<std::size_t>(t[1])],
                              m.vertices[static_cast<std::size_t>(t[2])]);
  return s / (4 * std::numbers::pi);
}

//! Exact distance, exact winding number and the rule's sign, O(#F) per point.
inline BruteSample brute_force(const TriangleMesh& m, const Vec3& p) {
  BruteSample r;
  std::vector<double> d2(m.triangles.size());
  double best = std::numeric_limits<double>::infinity();
  for (std::size_t t = 0; t < m.triangles.size(); ++t) {
    const Vec3i& f = m.triangles[t];
    d2[t] = closest_point_on_triangle(p, m.vertices[static_cast<std::size_t>(f[0])],
                                      m.vertices[static_cast<std::size_t>(f[1])],
                                      m.vertices[static_cast<std::size_t>(f[2])]);
    best = std::min(best, d2[t]);
  }
  r.distance = std::sqrt(best);
  r.winding = brute_winding(m, p);
  bool any_in = false, any_out = false;
  for (std::size_t t = 0; t < m.triangles.size(); ++t) {
    if (!(std::sqrt(d2[t]) <= r.distance * (1 + 1e-9) + 1e-12)) continue;
    const Vec3i& f = m.triangles[t];
    const Vec3 centroid = (m.vertices[static_cast<std::size_t>(f[0])] +
                           m.vertices[static_cast<std::size_t>(f[1])] +
                           m.vertices[static_cast<std::size_t>(f[2])]) / 3.0;
    const double tau = std::clamp(brute_winding(m, centroid), 0.0, 0.5);
    (r.winding > tau ? any_in : any_out) = true;
    r.margin = std::min(r.margin, std::abs(r.winding - tau));
  }
  r.sign = any_in && any_out ? 0 : (any_in ? -1 : 1);
  return r;
}

}  // namespace a3syn::test
