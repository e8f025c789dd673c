#include <gtest/gtest.h>

#include <cmath>

#include "a3syn/core/errors.h"
#include "a3syn/render/rasterizer.h"
#include "fixtures.h"
#include "raycast.h"

namespace a3syn {
namespace {

using test::make_box_mesh;
using test::make_quad;

Camera front_camera(int w, int h, const Vec3& eye = Vec3(0, 0, 5)) {
  Camera c = camera_from_fov(w, h, 45);
  look_at(c, eye, Vec3::Zero());
  return c;
}

TEST(Rasterizer, TwoTrianglesCoverEveryPixelOnce) {
  // A quad bigger than the view: every pixel centre must land in exactly one of its halves,
  // including those on the shared diagonal.
  const TriangleMesh quad =
      make_quad(Vec3(-10, -10, 0), Vec3(10, -10, 0), Vec3(10, 10, 0), Vec3(-10, 10, 0));
  for (int size : {64, 65}) {
    const RasterBuffers b = rasterize({&quad}, front_camera(size, size));
    int count[2] = {0, 0};
    for (std::size_t i = 0; i < b.pixel_count(); ++i) {
      ASSERT_EQ(b.mesh_id[i], 0);
      ++count[b.triangle_id[i]];
    }
    EXPECT_EQ(count[0] + count[1], size * size);
    EXPECT_GT(count[0], 0);
    EXPECT_GT(count[1], 0);
  }
}

TEST(Rasterizer, FanIsWatertight) {
  // A disc of 97 thin triangles meeting at a centre that sits exactly on a pixel centre: no
  // pixel centre inside the disc is missed, none outside is drawn.
  TriangleMesh fan;
  const int n = 97;
  fan.vertices.push_back(Vec3(0.0, 0.0, 0.0));
  for (int i = 0; i < n; ++i) {
    const double a = 2 * 3.141592653589793 * i / n + 0.1;
    fan.vertices.push_back(Vec3(std::cos(a), std::sin(a), 0.0));
  }
  for (int i = 0; i < n; ++i) fan.triangles.emplace_back(0, 1 + i, 1 + (i + 1) % n);
  const Camera cam = front_camera(128, 128);
  const RasterBuffers b = rasterize({&fan}, cam);
  int mismatches = 0;
  for (int y = 0; y < 128; ++y)
    for (int x = 0; x < 128; ++x) {
      const test::RayHit hit = test::brute_force_cast({&fan}, cam, x, y);
      const bool drawn = b.mesh_id[b.index(x, y)] == 0;
      // Brute force counts edge points as inside for both neighbours; only disagreement on
      // coverage itself matters here.
      mismatches += drawn != (hit.mesh == 0);
    }
  EXPECT_EQ(mismatches, 0);
}

TEST(Rasterizer, DepthAndBarycentricsArePerspectiveCorrect) {
  // A plane tilted away from the camera: depth at each pixel is the ray's hit, and the
  // barycentrics give back the hit point.
  const TriangleMesh quad =
      make_quad(Vec3(-2, -1.5, 1.0), Vec3(2, -1.5, 1.0), Vec3(2, 1.5, -3.0), Vec3(-2, 1.5, -3.0));
  const Camera cam = front_camera(96, 80);
  RasterOptions opt;
  opt.barycentrics = true;
  const RasterBuffers b = rasterize({&quad}, cam, opt);
  const Vec3 n =
      (quad.vertices[1] - quad.vertices[0]).cross(quad.vertices[2] - quad.vertices[0]).normalized();
  int hits = 0;
  double worst_depth = 0, worst_point = 0;
  for (int y = 0; y < cam.height; ++y)
    for (int x = 0; x < cam.width; ++x) {
      const std::size_t i = b.index(x, y);
      if (b.mesh_id[i] < 0) continue;
      ++hits;
      const Vec3 d = pixel_ray(cam, x + 0.5, y + 0.5);
      const double t = (quad.vertices[0] - cam.position()).dot(n) / d.dot(n);
      worst_depth = std::max(worst_depth, std::abs(b.depth[i] - t) / t);
      const Vec3i& f = quad.triangles[b.triangle_id[i]];
      const Vec2f bb = b.bary[i];
      const Vec3 p = (1 - bb[0] - bb[1]) * quad.vertices[f[0]] + bb[0] * quad.vertices[f[1]] +
                     bb[1] * quad.vertices[f[2]];
      worst_point = std::max(worst_point, (p - (cam.position() + t * d)).norm());
    }
  EXPECT_GT(hits, 1000);
  EXPECT_LT(worst_depth, 1e-6);
  EXPECT_LT(worst_point, 1e-5);
}

TEST(Rasterizer, NearerSurfaceWinsWhateverTheOrder) {
  const TriangleMesh far =
      make_quad(Vec3(-3, -3, -1), Vec3(3, -3, -1), Vec3(3, 3, -1), Vec3(-3, 3, -1));
  const TriangleMesh near =
      make_quad(Vec3(-0.5, -0.5, 1), Vec3(0.5, -0.5, 1), Vec3(0.5, 0.5, 1), Vec3(-0.5, 0.5, 1));
  const Camera cam = front_camera(64, 64);
  const RasterBuffers a = rasterize({&far, &near}, cam);
  const RasterBuffers b = rasterize({&near, &far}, cam);
  const std::size_t centre = a.index(32, 32), corner = a.index(2, 2);
  EXPECT_EQ(a.mesh_id[centre], 1);
  EXPECT_EQ(b.mesh_id[centre], 0);
  EXPECT_NEAR(a.depth[centre], 4.0, 1e-5);
  EXPECT_EQ(a.mesh_id[corner], 0);
  EXPECT_EQ(b.mesh_id[corner], 1);
  EXPECT_NEAR(a.depth[corner], b.depth[corner], 0);
}

TEST(Rasterizer, BackFacesAreDrawn) {
  TriangleMesh front = make_quad(Vec3(-1, -1, 0), Vec3(1, -1, 0), Vec3(1, 1, 0), Vec3(-1, 1, 0));
  TriangleMesh back = front;
  for (Vec3i& t : back.triangles) std::swap(t[1], t[2]);
  const Camera cam = front_camera(32, 32);
  const RasterBuffers a = rasterize({&front}, cam), b = rasterize({&back}, cam);
  int na = 0, nb = 0;
  for (std::size_t i = 0; i < a.pixel_count(); ++i)
    na += a.mesh_id[i] == 0, nb += b.mesh_id[i] == 0;
  EXPECT_GT(na, 100);
  EXPECT_EQ(na, nb);
}

TEST(Rasterizer, NearPlaneClipsGeometryBehindTheCamera) {
  // A ground plane running from far in front to far behind the camera: only the part in
  // front shows, as ray casting says; the part behind would otherwise project upside down.
  const TriangleMesh ground =
      make_quad(Vec3(-50, -1, 50), Vec3(50, -1, 50), Vec3(50, -1, -50), Vec3(-50, -1, -50));
  Camera cam = camera_from_fov(80, 60, 45);
  look_at(cam, Vec3(0, 0, 0), Vec3(0, 0, -1));
  cam.near = 0.05;
  const RasterBuffers b = rasterize({&ground}, cam);
  int mismatch = 0, covered = 0;
  double worst = 0;
  for (int y = 0; y < cam.height; ++y)
    for (int x = 0; x < cam.width; ++x) {
      const test::RayHit hit = test::brute_force_cast({&ground}, cam, x, y);
      const std::size_t i = b.index(x, y);
      mismatch += (hit.mesh == 0) != (b.mesh_id[i] == 0);
      if (hit.mesh == 0 && b.mesh_id[i] == 0) {
        ++covered;
        worst = std::max(worst, std::abs(b.depth[i] - hit.depth) / hit.depth);
      }
    }
  EXPECT_EQ(mismatch, 0);
  // The lower half, below the horizon, but for the first row: its rays meet y = -1 beyond
  // the plane's 50 m edge (72.4 px focal length: distance 72.4 / 0.5 = 145 m).
  EXPECT_EQ(covered, 80 * 29);
  EXPECT_LT(worst, 1e-5);
  // Looking away from the plane entirely: nothing.
  look_at(cam, Vec3(0, 0, 0), Vec3(0, 1, 0), Vec3::UnitZ());
  const RasterBuffers up = rasterize({&ground}, cam);
  for (int id : up.mesh_id) ASSERT_EQ(id, -1);
}

//! Intersecting boxes and random triangles crossing the near plane, seen from above.
struct BoxesAndSoup {
  TriangleMesh boxes = make_box_mesh(Vec3(-1, -1, -1), Vec3(1, 0.5, 1));
  TriangleMesh soup = test::make_random_triangles(300, Vec3(-2, -2, -2), Vec3(2, 2, 4.8), 1.5, 7);
  Camera cam = camera_from_fov(120, 90, 60);
  BoxesAndSoup() {
    append_mesh(boxes, make_box_mesh(Vec3(0.3, -0.2, 0.2), Vec3(1.4, 1.3, 1.5)));
    look_at(cam, Vec3(0.5, 1.0, 4.0), Vec3(0, 0, 0));
    cam.near = 0.1;
  }
};

TEST(Rasterizer, AgreesWithBruteForceRayCasting) {
  // Boxes and random triangles (intersecting, crossing the near plane): ids agree on at
  // least 99.5% of pixels, depth within 1e-4 relative where they agree.
  const BoxesAndSoup scene;
  const Camera& cam = scene.cam;
  const std::vector<const TriangleMesh*> meshes{&scene.boxes, &scene.soup};
  const RasterBuffers b = rasterize(meshes, cam);
  int agree = 0, hits = 0;
  double worst = 0;
  for (int y = 0; y < cam.height; ++y)
    for (int x = 0; x < cam.width; ++x) {
      const test::RayHit hit = test::brute_force_cast(meshes, cam, x, y);
      const std::size_t i = b.index(x, y);
      hits += hit.mesh >= 0;
      if (hit.mesh == b.mesh_id[i] && hit.triangle == b.triangle_id[i]) {
        ++agree;
        if (hit.mesh >= 0) worst = std::max(worst, std::abs(b.depth[i] - hit.depth) / hit.depth);
      }
    }
  EXPECT_GT(hits, cam.width * cam.height / 3);
  EXPECT_GE(agree, 0.995 * cam.width * cam.height);
  EXPECT_LT(worst, 1e-4);
}

TEST(Rasterizer, WindowMatchesTheFullRenderInsideAndIsEmptyOutside) {
  // The same scene as above (intersecting boxes, random triangles crossing the near plane):
  // every buffer agrees bit for bit inside the window, and nothing is drawn outside it.
  const BoxesAndSoup scene;
  const Camera& cam = scene.cam;
  const std::vector<const TriangleMesh*> meshes{&scene.boxes, &scene.soup};
  RasterOptions full_opt;
  full_opt.barycentrics = true;
  const RasterBuffers full = rasterize(meshes, cam, full_opt);
  for (const PixelWindow w : {PixelWindow{17, 9, 70, 52}, PixelWindow{-5, 40, 200, 41},
                              PixelWindow{119, 89, 119, 89}, PixelWindow{30, 30, 29, 60}}) {
    RasterOptions opt = full_opt;
    opt.window = w;
    const RasterBuffers b = rasterize(meshes, cam, opt);
    int inside = 0;
    for (int y = 0; y < cam.height; ++y)
      for (int x = 0; x < cam.width; ++x) {
        const std::size_t i = b.index(x, y);
        if (x >= w.x0 && x <= w.x1 && y >= w.y0 && y <= w.y1) {
          ++inside;
          ASSERT_EQ(b.mesh_id[i], full.mesh_id[i]) << x << "," << y;
          ASSERT_EQ(b.triangle_id[i], full.triangle_id[i]) << x << "," << y;
          ASSERT_EQ(b.depth[i], full.depth[i]) << x << "," << y;
          ASSERT_EQ(b.bary[i], full.bary[i]) << x << "," << y;
        } else {
          ASSERT_EQ(b.mesh_id[i], -1) << x << "," << y;
          ASSERT_EQ(b.triangle_id[i], -1);
          ASSERT_TRUE(std::isinf(b.depth[i]));
        }
      }
    EXPECT_EQ(inside, w.empty() ? 0
                                : (std::min(w.x1, cam.width - 1) - std::max(w.x0, 0) + 1) *
                                      (std::min(w.y1, cam.height - 1) - std::max(w.y0, 0) + 1));
  }
}

TEST(Rasterizer, BadInput) {
  const TriangleMesh quad =
      make_quad(Vec3(-1, -1, 0), Vec3(1, -1, 0), Vec3(1, 1, 0), Vec3(-1, 1, 0));
  Camera cam = front_camera(16, 16);
  cam.width = 0;
  EXPECT_THROW(rasterize({&quad}, cam), InvalidInput);
  cam = front_camera(16, 16);
  const TriangleMesh empty;
  EXPECT_THROW(rasterize({&empty}, cam), InvalidInput);
  EXPECT_THROW(rasterize({}, cam), InvalidInput);
  TriangleMesh broken = quad;
  broken.triangles[1][2] = 4;
  EXPECT_THROW(rasterize({&broken}, cam), InvalidInput);
  TriangleMesh nan = quad;
  nan.vertices[0].x() = std::nan("");
  EXPECT_THROW(rasterize({&nan}, cam), InvalidInput);
  // An empty mesh beside a real one is fine.
  EXPECT_NO_THROW(rasterize({&quad, &empty}, cam));
}

}  // namespace
}  // namespace a3syn
