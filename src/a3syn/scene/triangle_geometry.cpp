#include "a3syn/scene/triangle_geometry.h"

#include <algorithm>
#include <cmath>

namespace a3syn {

double closest_point_on_triangle(const Vec3& p, const Vec3& a, const Vec3& b, const Vec3& c,
                                 Vec3* closest) {
  // Voronoi regions of the vertices, then edges, then the face (Ericson 5.1.5).
  const Vec3 ab = b - a, ac = c - a, ap = p - a;
  const double d1 = ab.dot(ap), d2 = ac.dot(ap);
  Vec3 q;
  if (d1 <= 0 && d2 <= 0) {
    q = a;
  } else {
    const Vec3 bp = p - b;
    const double d3 = ab.dot(bp), d4 = ac.dot(bp);
    if (d3 >= 0 && d4 <= d3) {
      q = b;
    } else {
      const double vc = d1 * d4 - d3 * d2;
      if (vc <= 0 && d1 >= 0 && d3 <= 0 && d1 - d3 > 0) {
        q = a + (d1 / (d1 - d3)) * ab;
      } else {
        const Vec3 cp = p - c;
        const double d5 = ab.dot(cp), d6 = ac.dot(cp);
        if (d6 >= 0 && d5 <= d6) {
          q = c;
        } else {
          const double vb = d5 * d2 - d1 * d6;
          if (vb <= 0 && d2 >= 0 && d6 <= 0 && d2 - d6 > 0) {
            q = a + (d2 / (d2 - d6)) * ac;
          } else {
            const double va = d3 * d6 - d5 * d4;
            if (va <= 0 && (d4 - d3) >= 0 && (d5 - d6) >= 0 && (d4 - d3) + (d5 - d6) > 0) {
              q = b + ((d4 - d3) / ((d4 - d3) + (d5 - d6))) * (c - b);
            } else {
              const double sum = va + vb + vc;
              if (sum > 0) {
                q = a + ab * (vb / sum) + ac * (vc / sum);
              } else {
                // Degenerate (collinear) triangle missed by the tests above: nearest of its
                // three edges as segments.
                auto seg = [&](const Vec3& s0, const Vec3& s1) {
                  const Vec3 e = s1 - s0;
                  const double len2 = e.squaredNorm();
                  const double t = len2 > 0 ? std::clamp((p - s0).dot(e) / len2, 0.0, 1.0) : 0.0;
                  return Vec3(s0 + t * e);
                };
                const Vec3 q0 = seg(a, b), q1 = seg(b, c), q2 = seg(c, a);
                q = q0;
                if ((q1 - p).squaredNorm() < (q - p).squaredNorm()) q = q1;
                if ((q2 - p).squaredNorm() < (q - p).squaredNorm()) q = q2;
              }
            }
          }
        }
      }
    }
  }
  if (closest) *closest = q;
  return (q - p).squaredNorm();
}

double ray_triangle(const Vec3& origin, const Vec3& dir, const Vec3& a, const Vec3& b,
                    const Vec3& c, double t_min, double t_max) {
  const Vec3 e1 = b - a, e2 = c - a;
  const Vec3 pv = dir.cross(e2);
  const double det = e1.dot(pv);
  if (std::abs(det) < 1e-300) return -1.0;
  const double inv = 1.0 / det;
  const Vec3 tv = origin - a;
  const double u = tv.dot(pv) * inv;
  if (u < 0 || u > 1) return -1.0;
  const Vec3 qv = tv.cross(e1);
  const double v = dir.dot(qv) * inv;
  if (v < 0 || u + v > 1) return -1.0;
  const double t = e2.dot(qv) * inv;
  return (t >= t_min && t <= t_max) ? t : -1.0;
}

}  // namespace a3syn
