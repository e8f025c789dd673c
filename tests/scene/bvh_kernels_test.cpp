// The SDF's kernels against brute force on built-in scenes: segment crossings and sheet
// counts, the packet winding number (bit for bit the single one), the boundary gradient
// bound, and closest points with the plane bound.
#include <gtest/gtest.h>

#include <random>

#include "a3syn/scene/boundary_edges.h"
#include "a3syn/scene/bvh.h"
#include "a3syn/scene/triangle_geometry.h"
#include "fixtures.h"

namespace a3syn {
namespace {

using test::box_mesh;
using test::plane_mesh;

// Two overlapping closed boxes, an open box and a plane: closed parts, open sheets,
// intersecting surfaces and shared edges.
TriangleMesh soup() {
  TriangleMesh m = box_mesh(Vec3(-1, -1, -1), Vec3(0.5, 0.5, 0.5));
  append_mesh(m, box_mesh(Vec3(-0.2, -0.3, -0.1), Vec3(1, 0.9, 0.8)));
  append_mesh(m, box_mesh(Vec3(1.2, -1, -1), Vec3(2, 0, 0), true));
  append_mesh(m, plane_mesh(3.0, -1.2, 4));
  return m;
}

Vec3 corner(const TriangleMesh& m, std::size_t t, int k) {
  return m.vertices[static_cast<std::size_t>(m.triangles[t][k])];
}

SegmentCrossing brute_crossings(const TriangleMesh& m, const Vec3& s, const Vec3& q, int& count) {
  count = 0;
  for (std::size_t t = 0; t < m.triangles.size(); ++t) {
    const SegmentCrossing x =
        segment_crossing(s, q, corner(m, t, 0), corner(m, t, 1), corner(m, t, 2));
    if (x == kAmbiguous) return kAmbiguous;
    count += x;
  }
  return kNoCrossing;
}

TEST(SegmentCrossing, AgreesWithRayHitsAndWindingJumps) {
  const TriangleMesh closed = box_mesh(Vec3(-1, -0.5, -0.7), Vec3(1, 0.5, 0.7));
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> u(-1.5, 1.5);
  int crossings = 0, decided = 0;
  for (int n = 0; n < 2000; ++n) {
    const Vec3 s(u(rng), u(rng), u(rng)), q(u(rng), u(rng), u(rng));
    for (std::size_t t = 0; t < closed.triangles.size(); ++t) {
      const Vec3 a = corner(closed, t, 0), b = corner(closed, t, 1), c = corner(closed, t, 2);
      const SegmentCrossing x = segment_crossing(s, q, a, b, c);
      if (x == kAmbiguous) continue;
      const bool hit = ray_triangle(s, q - s, a, b, c, 0.0, 1.0) >= 0;
      EXPECT_EQ(hit, x != kNoCrossing) << n << " " << t;
      if (x != kNoCrossing) {
        const double towards = (b - a).cross(c - a).dot(q - s);
        EXPECT_EQ(x == kFrontToBack, towards < 0) << n << " " << t;
        ++crossings;
      }
    }
    // A closed mesh's winding number is an integer off the surface and changes by exactly
    // the signed crossings.
    int count = 0;
    if (brute_crossings(closed, s, q, count) == kAmbiguous) continue;
    ++decided;
    EXPECT_NEAR(test::brute_winding(closed, q) - test::brute_winding(closed, s), count, 1e-9) << n;
  }
  EXPECT_GT(crossings, 500);
  EXPECT_GT(decided, 1900);
}

TEST(SegmentCrossing, DegenerateCasesAreAmbiguous) {
  const Vec3 a(0, 0, 0), b(1, 0, 0), c(0, 1, 0);  // front is +z
  EXPECT_EQ(segment_crossing(Vec3(0.2, 0.2, 1), Vec3(0.2, 0.2, -1), a, b, c), kFrontToBack);
  EXPECT_EQ(segment_crossing(Vec3(0.2, 0.2, -1), Vec3(0.2, 0.2, 1), a, b, c), kBackToFront);
  EXPECT_EQ(segment_crossing(Vec3(2, 2, 1), Vec3(2, 2, -1), a, b, c), kNoCrossing);
  EXPECT_EQ(segment_crossing(Vec3(0.2, 0.2, 1), Vec3(0.2, 0.2, 0.5), a, b, c), kNoCrossing);
  // Through an edge, through a vertex, ending on the face, lying in its plane.
  EXPECT_EQ(segment_crossing(Vec3(0.5, 0, 1), Vec3(0.5, 0, -1), a, b, c), kAmbiguous);
  EXPECT_EQ(segment_crossing(Vec3(0, 0, 1), Vec3(0, 0, -1), a, b, c), kAmbiguous);
  EXPECT_EQ(segment_crossing(Vec3(0.2, 0.2, 1), Vec3(0.2, 0.2, 0), a, b, c), kAmbiguous);
  EXPECT_EQ(segment_crossing(Vec3(-1, 0.2, 0), Vec3(2, 0.2, 0), a, b, c), kAmbiguous);
  // A degenerate (collinear) triangle is never crossed; near it the answer is ambiguous.
  EXPECT_NE(std::abs(static_cast<int>(
                segment_crossing(Vec3(0.5, 0, 1), Vec3(0.5, 0, -1), a, b, Vec3(2, 0, 0)))),
            1);
  // A zero-length segment crosses nothing.
  EXPECT_EQ(segment_crossing(Vec3(0.2, 0.2, 1), Vec3(0.2, 0.2, 1), a, b, c), kNoCrossing);
}

TEST(SheetCrossings, EqualsTheSumOverAllTriangles) {
  const TriangleMesh m = soup();
  const TriangleBvh bvh(m.vertices, m.triangles);
  std::mt19937 rng(4);
  std::uniform_real_distribution<double> u(-2.5, 2.5), step(-0.3, 0.3);
  int decided = 0, nonzero = 0;
  for (int n = 0; n < 3000; ++n) {
    const Vec3 s(u(rng), u(rng), u(rng));
    // Short segments (as the sign pass asks) and long ones across the scene.
    const Vec3 q =
        n % 2 ? Vec3(s + Vec3(step(rng), step(rng), step(rng))) : Vec3(u(rng), u(rng), u(rng));
    int count = 0;
    const bool ambiguous = brute_crossings(m, s, q, count) == kAmbiguous;
    const std::optional<int> got = bvh.sheet_crossings(s, q);
    ASSERT_EQ(got.has_value(), !ambiguous) << n;
    if (!got) continue;
    EXPECT_EQ(*got, count) << n;
    ++decided;
    if (count != 0) ++nonzero;
  }
  EXPECT_GT(decided, 2900);
  EXPECT_GT(nonzero, 300);
  // Along a shared edge of the plane's quads: ambiguous.
  EXPECT_FALSE(bvh.sheet_crossings(Vec3(0, -1, 0), Vec3(0, -1.4, 0)).has_value());
  // Nothing to cross in an empty tree.
  EXPECT_EQ(TriangleBvh().sheet_crossings(Vec3(0, 0, 0), Vec3(1, 1, 1)), 0);
}

TEST(WindingNumbers, PacketsEqualSinglePointsBitForBit) {
  const TriangleMesh m = soup();
  const TriangleBvh bvh(m.vertices, m.triangles);
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> u(-4, 4), near(-0.05, 0.05);
  std::vector<Vec3> points;
  // Clusters of nearby points (as the sign pass packs them), scattered points, points on the
  // surface and at vertices, far away points.
  for (int k = 0; k < 4; ++k) {
    const Vec3 c(u(rng), u(rng), u(rng));
    for (int i = 0; i < 40; ++i) points.push_back(c + Vec3(near(rng), near(rng), near(rng)));
  }
  for (int i = 0; i < 50; ++i) points.emplace_back(u(rng), u(rng), u(rng));
  for (std::size_t v = 0; v < m.vertices.size(); v += 3) points.push_back(m.vertices[v]);
  points.emplace_back(0.1, -1.2, 0.3);
  points.emplace_back(1e6, -3e5, 2e5);
  for (const double beta : {2.0, 1.0, 0.0}) {
    for (const std::size_t n :
         {std::size_t{1}, std::size_t{63}, std::size_t{64}, std::size_t{65}, points.size()}) {
      std::vector<double> w(n, -7.0);
      bvh.winding_numbers(std::span<const Vec3>(points.data(), n), w, beta);
      for (std::size_t i = 0; i < n; ++i)
        ASSERT_EQ(w[i], bvh.winding_number(points[i], beta)) << "beta " << beta << " point " << i;
    }
  }
  std::vector<double> w(3, -7.0);
  TriangleBvh().winding_numbers(std::span<const Vec3>(points.data(), 3), w);
  EXPECT_EQ(w, std::vector<double>(3, 0.0));
}

TEST(BoundaryEdges, GradientBoundHoldsOffTheSurface) {
  for (const TriangleMesh& m :
       {box_mesh(Vec3(-1, -0.5, -0.7), Vec3(1, 0.5, 0.7), true), plane_mesh(1.0, 0.0, 3), soup()}) {
    const BoundaryEdges edges(m.vertices, m.triangles);
    const TriangleBvh bvh(m.vertices, m.triangles);
    std::mt19937 rng(6);
    std::uniform_real_distribution<double> u(-2.5, 2.5), size(0.01, 0.4), unit(0, 1);
    int checked = 0;
    for (int n = 0; n < 400; ++n) {
      const Vec3 lo(u(rng), u(rng), u(rng));
      const Eigen::AlignedBox3d box(lo, lo + Vec3::Constant(size(rng)));
      const double bound = edges.gradient_bound(box);
      if (!std::isfinite(bound)) continue;
      for (int k = 0; k < 5; ++k) {
        const Vec3 p = box.min() + box.sizes().cwiseProduct(Vec3(unit(rng), unit(rng), unit(rng)));
        const double h = 1e-5;
        if (bvh.closest_point(p).distance < 10 * h) continue;
        Vec3 g;
        for (int a = 0; a < 3; ++a)
          g[a] = (test::brute_winding(m, p + h * Vec3::Unit(a)) -
                  test::brute_winding(m, p - h * Vec3::Unit(a))) /
                 (2 * h);
        EXPECT_LE(g.norm(), bound * (1 + 1e-4) + 1e-6) << n;
        ++checked;
      }
    }
    EXPECT_GT(checked, 200);
  }
  // A closed mesh has no boundary: w is constant off the surface.
  const TriangleMesh closed = box_mesh(Vec3(-1, -1, -1), Vec3(1, 1, 1));
  EXPECT_EQ(BoundaryEdges(closed.vertices, closed.triangles)
                .gradient_bound(Eigen::AlignedBox3d(Vec3(2, 2, 2), Vec3(3, 3, 3))),
            0.0);
}

TEST(ClosestPoint, MatchesBruteForceWithAndWithoutBound) {
  TriangleMesh m = soup();
  // A sliver (its plane bound must not prune wrongly) and a zero-area triangle.
  const int v0 = static_cast<int>(m.vertices.size());
  m.vertices.emplace_back(0, 2, 0);
  m.vertices.emplace_back(1, 2, 0);
  m.vertices.emplace_back(0.5, 2 + 1e-7, 0);
  m.vertices.emplace_back(2, 2, 0);
  m.triangles.emplace_back(v0, v0 + 1, v0 + 2);
  m.triangles.emplace_back(v0, v0 + 1, v0 + 3);
  const TriangleBvh bvh(m.vertices, m.triangles);
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(-3, 3);
  std::vector<Vec3> points;
  for (int i = 0; i < 1500; ++i) points.emplace_back(u(rng), u(rng), u(rng));
  for (const Vec3& v : m.vertices) points.push_back(v);
  points.emplace_back(0.5, 2.5, 0);
  for (const Vec3& p : points) {
    double best = std::numeric_limits<double>::infinity();
    for (std::size_t t = 0; t < m.triangles.size(); ++t)
      best = std::min(
          best, closest_point_on_triangle(p, corner(m, t, 0), corner(m, t, 1), corner(m, t, 2)));
    const TriangleBvh::ClosestHit hit = bvh.closest_point(p);
    ASSERT_GE(hit.triangle, 0);
    EXPECT_EQ(hit.distance, std::sqrt(best));
    const TriangleBvh::ClosestHit bounded = bvh.closest_point(p, std::sqrt(best) * 1.001 + 1e-12);
    EXPECT_EQ(bounded.distance, hit.distance);
    if (best > 1e-12) {
      EXPECT_LT(bvh.closest_point(p, std::sqrt(best) * 0.999).triangle, 0);
    }
  }
}

}  // namespace
}  // namespace a3syn
