#include <gtest/gtest.h>

#include "a3syn/core/errors.h"
#include "a3syn/render/layers.h"
#include "fixtures.h"

namespace a3syn {
namespace {

Camera front_camera(int w, int h) {
  Camera c = camera_from_fov(w, h, 45);
  look_at(c, Vec3(0, 0, 6), Vec3::Zero());
  return c;
}

TEST(Layers, VertexVisibilityFrontBackAndBehindAWall) {
  const TriangleMesh sphere = test::make_sphere_mesh(Vec3::Zero(), 1.0, 16, 32);
  const Camera cam = front_camera(256, 256);
  LayerOptions opt;
  opt.rgb = false;
  const ObjectLayers open = render_layers(sphere, nullptr, cam, opt);
  ASSERT_EQ(open.vertex_visible.size(), sphere.vertices.size());
  int facing = 0, facing_seen = 0, away = 0, away_seen = 0;
  for (std::size_t v = 0; v < sphere.vertices.size(); ++v) {
    const double z = sphere.vertices[v].z();  // the camera is on +Z
    if (z > 0.3) ++facing, facing_seen += open.vertex_visible[v];
    if (z < -0.3) ++away, away_seen += open.vertex_visible[v];
  }
  EXPECT_GT(facing, 50);
  EXPECT_EQ(facing_seen, facing);  // every vertex facing the camera is visible
  EXPECT_EQ(away_seen, 0);         // none on the far side of the body
  EXPECT_EQ(open.object_pixels, open.visible_pixels);

  // A wall between camera and object hides everything.
  const TriangleMesh wall =
      test::make_quad(Vec3(-3, -3, 2), Vec3(3, -3, 2), Vec3(3, 3, 2), Vec3(-3, 3, 2));
  const ObjectLayers hidden = render_layers(sphere, &wall, cam, opt);
  for (std::uint8_t v : hidden.vertex_visible) ASSERT_EQ(v, 0);
  EXPECT_EQ(hidden.visible_pixels, 0);
  EXPECT_EQ(hidden.object_pixels, open.object_pixels);

  // A wall covering the left half hides only vertices on the left.
  const TriangleMesh half =
      test::make_quad(Vec3(-3, -3, 2), Vec3(0, -3, 2), Vec3(0, 3, 2), Vec3(-3, 3, 2));
  const ObjectLayers part = render_layers(sphere, &half, cam, opt);
  for (std::size_t v = 0; v < sphere.vertices.size(); ++v) {
    const Vec3& p = sphere.vertices[v];
    if (p.x() < -0.3) {
      EXPECT_EQ(part.vertex_visible[v], 0) << v;
    }
    if (p.x() > 0.3 && p.z() > 0.3) {
      EXPECT_EQ(part.vertex_visible[v], 1) << v;
    }
  }
  EXPECT_GT(part.visible_pixels, 0.4 * part.object_pixels);
  EXPECT_LT(part.visible_pixels, 0.6 * part.object_pixels);
  // Masks: visible within the object's silhouette.
  for (std::size_t i = 0; i < part.visible_mask.data.size(); ++i)
    if (part.visible_mask.data[i]) {
      ASSERT_EQ(part.object_mask.data[i], 255);
    }
}

TEST(Layers, RgbAndDepthLayers) {
  const TriangleMesh box = test::make_box_mesh(Vec3(-1, -1, -1), Vec3(1, 1, 1));
  const Camera cam = front_camera(64, 64);
  const ObjectLayers l = render_layers(box, nullptr, cam);
  ASSERT_EQ(l.rgb.width, 64);
  ASSERT_EQ(l.rgb.channels, 3);
  EXPECT_NEAR(l.buffers.depth[l.buffers.index(32, 32)], 5.0, 1e-5);
  EXPECT_NE(l.rgb.at(32, 32, 0), 255);  // object, not the white background
  EXPECT_EQ(l.rgb.at(0, 0, 0), 255);
  const Image d = depth_preview(l.buffers);
  EXPECT_EQ(d.at(0, 0), 0);
  EXPECT_GT(d.at(32, 32), 200);
}

TEST(Layers, WindingNumber) {
  const TriangleMesh box = test::make_box_mesh(Vec3(-1, -1, -1), Vec3(1, 1, 1));
  EXPECT_NEAR(winding_number(box, Vec3(0.2, 0.3, -0.1)), 1.0, 1e-9);
  EXPECT_NEAR(winding_number(box, Vec3(3, 0, 0)), 0.0, 1e-9);
}

TEST(Layers, BadInput) {
  const TriangleMesh box = test::make_box_mesh(Vec3(-1, -1, -1), Vec3(1, 1, 1));
  Camera inside = camera_from_fov(32, 32, 45);
  look_at(inside, Vec3(0.1, 0.2, 0.3), Vec3(0, 0, -1));
  EXPECT_THROW(render_layers(box, nullptr, inside), InvalidInput);
  const TriangleMesh empty;
  EXPECT_THROW(render_layers(empty, nullptr, front_camera(32, 32)), InvalidInput);
  EXPECT_THROW(render_layers(box, &empty, front_camera(32, 32)), InvalidInput);
  Camera zero = front_camera(32, 32);
  zero.width = 0;
  EXPECT_THROW(render_layers(box, nullptr, zero), InvalidInput);
}

}  // namespace
}  // namespace a3syn
