#include <gtest/gtest.h>

#include <cmath>
#include <set>

#include "a3syn/core/errors.h"
#include "a3syn/render/camera_ring.h"
#include "a3syn/render/view_selection.h"
#include "fixtures.h"

namespace a3syn {
namespace {

TEST(CameraRing, HundredViewsFramingTheObject) {
  const TriangleMesh box = test::make_box_mesh(Vec3(-0.3, 0, -0.8), Vec3(0.3, 0.7, 0.8));
  const BoundingSphere s = bounding_sphere(box.vertices);
  RingOptions opt;
  opt.width = 128;
  opt.height = 96;
  const std::vector<RingView> ring = camera_ring(s, opt);
  ASSERT_EQ(ring.size(), 100u);
  const double d = fitting_distance(s, opt);
  for (std::size_t i = 0; i < ring.size(); ++i) {
    const Camera& c = ring[i].camera;
    EXPECT_NEAR((c.position() - s.center).norm(), d, 1e-9);
    EXPECT_NEAR((project(c, s.center) - Vec2(64, 48)).norm(), 0, 1e-9);
    const double el = std::asin((c.position() - s.center).y() / d) * 180 / 3.141592653589793;
    EXPECT_NEAR(el, opt.elevations_deg[i / 20], 1e-9);
    for (const Vec3& v : box.vertices) {  // the whole object is in the image
      const Vec2 p = project(c, v);
      EXPECT_TRUE(p.x() > 0 && p.x() < 128 && p.y() > 0 && p.y() < 96);
    }
  }
  // Azimuth 0 is the +Z side, azimuth 90 (index 5 of 20) the +X side.
  EXPECT_GT((ring[0].camera.position() - s.center).z(),
            0.9 * d * std::cos(10 * 3.141592653589793 / 180));
  EXPECT_GT((ring[5].camera.position() - s.center).x(),
            0.9 * d * std::cos(10 * 3.141592653589793 / 180));
}

TEST(CameraRing, BadInput) {
  EXPECT_THROW(bounding_sphere({}), InvalidInput);
  BoundingSphere s;
  s.radius = 1;
  EXPECT_THROW(orbit_camera(s, 0, 10, 0.5), InvalidInput);  // inside the object
  RingOptions opt;
  opt.width = 0;
  EXPECT_THROW(camera_ring(s, opt), InvalidInput);
}

TEST(ViewSelection, StatsFromRenders) {
  const TriangleMesh box = test::make_box_mesh(Vec3(-1, -1, -1), Vec3(1, 1, 1));
  const TriangleMesh wall =
      test::make_quad(Vec3(-4, -4, 2), Vec3(0, -4, 2), Vec3(0, 4, 2), Vec3(-4, 4, 2));
  const BoundingSphere s = bounding_sphere(box.vertices);
  RingOptions opt;
  opt.width = opt.height = 64;
  std::vector<Camera> cams;
  for (const RingView& v : camera_ring(s, opt)) cams.push_back(v.camera);
  const std::vector<ViewStats> st = view_stats(box, &wall, cams);
  ASSERT_EQ(st.size(), 100u);
  // Front views (azimuth 0, camera on +Z behind the half wall) are partly hidden, back ones not.
  EXPECT_LT(st[0].visibility, 0.9);
  EXPECT_NEAR(st[10].visibility, 1.0, 1e-12);
  for (const ViewStats& v : st) {
    EXPECT_GT(v.object_pixels, 0);
    EXPECT_NEAR(v.occlusion, 1 - v.visibility, 1e-12);
  }
}

TEST(ViewSelection, StatsEqualThoseOfFullRenders) {
  // view_stats draws the scene only around the object's pixels; the counts must be those of
  // full renders of the object alone and with the scene, in every view of the ring. The
  // scene: a floor the box stands on (contact: depth ties along the touching edge), a wall
  // hiding part of it from some sides, and random triangles, some in front of the camera.
  TriangleMesh box = test::make_box_mesh(Vec3(-1, 0, -1), Vec3(1, 1.5, 1));
  TriangleMesh scene =
      test::make_quad(Vec3(-9, 0, -9), Vec3(9, 0, -9), Vec3(9, 0, 9), Vec3(-9, 0, 9));
  append_mesh(scene, test::make_quad(Vec3(-4, 0, 2), Vec3(0, 0, 2), Vec3(0, 1, 2), Vec3(-4, 1, 2)));
  append_mesh(scene, test::make_random_triangles(200, Vec3(-6, -1, -6), Vec3(6, 4, 6), 0.8, 3));
  RingOptions opt;
  opt.width = opt.height = 48;
  std::vector<Camera> cams;
  for (const RingView& v : camera_ring(bounding_sphere(box.vertices), opt))
    cams.push_back(v.camera);
  const std::vector<ViewStats> st = view_stats(box, &scene, cams);
  ASSERT_EQ(st.size(), cams.size());
  int occluded = 0;
  for (std::size_t v = 0; v < cams.size(); ++v) {
    const ViewStats full =
        view_stats(rasterize({&box}, cams[v]), rasterize({&box, &scene}, cams[v]), 0);
    EXPECT_EQ(st[v].object_pixels, full.object_pixels) << v;
    EXPECT_EQ(st[v].visible_pixels, full.visible_pixels) << v;
    EXPECT_EQ(st[v].visibility, full.visibility) << v;
    occluded += full.visible_pixels < full.object_pixels;
  }
  EXPECT_GT(occluded, 10);  // the scene does hide the object in many views
}

std::vector<ViewStats> made_up_stats() {
  // (object pixels, visible pixels)
  const int data[][2] = {{100, 50},  {300, 285}, {200, 200}, {0, 0},
                         {250, 248}, {400, 100}, {500, 492}, {120, 120}};
  std::vector<ViewStats> st;
  for (const auto& d : data) {
    ViewStats s;
    s.object_pixels = d[0];
    s.visible_pixels = d[1];
    s.visibility = d[0] ? double(d[1]) / d[0] : 0;
    s.occlusion = 1 - s.visibility;
    st.push_back(s);
  }
  return st;
}

TEST(ViewSelection, Stage1LargestAmongLeastOccluded) {
  const std::vector<ViewStats> st = made_up_stats();
  // Least occlusion 0 (views 2, 7); within 0.02: also view 4 (0.008) and 6 (0.016).
  EXPECT_EQ(choose_stage1_view(st), 6);
  Stage1Options strict;
  strict.occlusion_tolerance = 0;
  EXPECT_EQ(choose_stage1_view(st, strict), 2);
  std::vector<ViewStats> none(3);
  EXPECT_THROW(choose_stage1_view(none), InvalidInput);
}

TEST(ViewSelection, Stage2FromTheBetterHalfSeeded) {
  const std::vector<ViewStats> st = made_up_stats();
  // Better half by visibility: 2, 7, 4, 6.
  const std::set<int> better{2, 7, 4, 6};
  const std::vector<int> a = choose_stage2_views(st, 4, 1);
  EXPECT_EQ(std::set<int>(a.begin(), a.end()), better);
  EXPECT_EQ(a, choose_stage2_views(st, 4, 1));
  const std::vector<int> b = choose_stage2_views(st, 2, 3);
  ASSERT_EQ(b.size(), 2u);
  EXPECT_NE(b[0], b[1]);
  for (int i : b) EXPECT_TRUE(better.count(i));
  // Seeds change the draw (over a few seeds at least two differ).
  std::set<std::vector<int>> draws;
  for (std::uint64_t seed = 0; seed < 8; ++seed) draws.insert(choose_stage2_views(st, 2, seed));
  EXPECT_GT(draws.size(), 1u);
}

}  // namespace
}  // namespace a3syn
