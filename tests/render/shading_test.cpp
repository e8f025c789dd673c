#include <gtest/gtest.h>

#include <cmath>

#include "a3syn/core/errors.h"
#include "a3syn/render/color.h"
#include "a3syn/render/shading.h"
#include "fixtures.h"

namespace a3syn {
namespace {

// Texture whose top half (first rows in memory) is red and bottom half blue.
Texture two_colour_texture() {
  Texture t;
  t.width = 4;
  t.height = 4;
  std::vector<std::uint8_t> rgba(64);
  for (int y = 0; y < 4; ++y)
    for (int x = 0; x < 4; ++x) {
      std::uint8_t* p = &rgba[(y * 4 + x) * 4];
      p[0] = y < 2 ? 200 : 0;
      p[1] = 0;
      p[2] = y < 2 ? 0 : 200;
      p[3] = 255;
    }
  t.rgba = share_bytes(std::move(rgba));
  return t;
}

Camera front_camera(int w, int h) {
  Camera c = camera_from_fov(w, h, 45);
  look_at(c, Vec3(0, 0, 5), Vec3::Zero());
  return c;
}

TEST(Color, SrgbRoundTripAndKnownValues) {
  EXPECT_NEAR(srgb_to_linear(0.5), 0.214041, 1e-6);
  EXPECT_NEAR(linear_to_srgb(0.214041), 0.5, 1e-6);
  for (int i = 0; i < 256; ++i)
    EXPECT_EQ(linear_to_srgb8(srgb8_to_linear(static_cast<std::uint8_t>(i))), i);
  EXPECT_EQ(linear_to_srgb8(2.0), 255);
  // The table lookup equals rounding the exact curve.
  for (int i = 0; i <= 100000; ++i) {
    const double x = i / 100000.0;
    ASSERT_EQ(linear_to_srgb8(x), std::lround(linear_to_srgb(x) * 255)) << x;
  }
  EXPECT_EQ(linear_to_srgb8(-1.0), 0);
}

TEST(Color, TextureSamplingFiltersInLinearSpace) {
  const Texture t = two_colour_texture();
  // v = 0 is the top row of the image (glTF): red there, blue at the bottom.
  EXPECT_NEAR(sample_texture_linear(t, 0.5, 0.2)[0], srgb8_to_linear(200), 1e-6);
  EXPECT_NEAR(sample_texture_linear(t, 0.5, 0.8)[2], srgb8_to_linear(200), 1e-6);
  // On the boundary the filter blends the decoded (linear) values, not the bytes.
  const Vec4f mid = sample_texture_linear(t, 0.5, 0.5);
  EXPECT_NEAR(mid[0], 0.5 * srgb8_to_linear(200), 1e-6);
  EXPECT_NEAR(mid[2], 0.5 * srgb8_to_linear(200), 1e-6);
  // Wrapping (REPEAT).
  EXPECT_NEAR((sample_texture_linear(t, 1.5, 2.2) - sample_texture_linear(t, 0.5, 0.2)).norm(), 0,
              1e-6);
}

TEST(Shading, TextureTimesFactorUprightWithLambert) {
  // A quad facing the camera, uv (0,0) at its top-left corner as glTF assets have it.
  TriangleMesh quad =
      test::make_quad(Vec3(-1, 1, 0), Vec3(1, 1, 0), Vec3(1, -1, 0), Vec3(-1, -1, 0));
  quad.textures.push_back(two_colour_texture());
  Material m;
  m.base_color_factor = Vec4(0.5, 1.0, 1.0, 1.0);
  m.base_color_texture = 0;
  quad.materials.push_back(m);
  quad.triangle_material = {0, 0};
  ShadeOptions opt;
  opt.light_direction = Vec3(0, 0, 1);  // head-on: Lambert factor 1
  opt.ambient = 0.2;
  opt.diffuse = 0.5;
  opt.background = {10, 20, 30};
  const Camera cam = front_camera(64, 64);
  const Image img = render_rgb({&quad}, cam, opt);
  ASSERT_EQ(img.channels, 3);
  // Upper part of the quad: red x factor 0.5 x (0.2 + 0.5).
  const std::uint8_t red = linear_to_srgb8(srgb8_to_linear(200) * 0.5 * 0.7);
  EXPECT_NEAR(img.at(32, 26, 0), red, 1);
  EXPECT_EQ(img.at(32, 26, 2), 0);
  EXPECT_NEAR(img.at(32, 38, 2), linear_to_srgb8(srgb8_to_linear(200) * 0.7), 1);
  EXPECT_EQ(img.at(32, 38, 0), 0);
  // Background corner.
  EXPECT_EQ(img.at(0, 0, 0), 10);
  EXPECT_EQ(img.at(0, 0, 1), 20);
  EXPECT_EQ(img.at(0, 0, 2), 30);
}

TEST(Shading, LambertFollowsTheLightAndBothSidesAreLit) {
  TriangleMesh quad =
      test::make_quad(Vec3(-1, -1, 0), Vec3(1, -1, 0), Vec3(1, 1, 0), Vec3(-1, 1, 0));
  const Camera cam = front_camera(32, 32);
  ShadeOptions opt;
  opt.default_color = Vec3::Constant(1.0);
  opt.ambient = 0.1;
  opt.diffuse = 0.8;
  opt.light_direction = Vec3(0, std::sin(1.0), std::cos(1.0));
  const RasterBuffers b = rasterize({&quad}, cam);
  const std::vector<Vec3f> lin = shade_linear(b, {&quad}, cam, opt);
  EXPECT_NEAR(lin[b.index(16, 16)][0], 0.1 + 0.8 * std::cos(1.0), 1e-5);
  for (Vec3i& t : quad.triangles) std::swap(t[1], t[2]);  // flipped: same light
  const std::vector<Vec3f> back = shade_linear(rasterize({&quad}, cam), {&quad}, cam, opt);
  EXPECT_NEAR(back[b.index(16, 16)][0], lin[b.index(16, 16)][0], 1e-6);
}

TEST(Shading, SupersamplingBlendsEdges) {
  const TriangleMesh quad =
      test::make_quad(Vec3(-1, -1, 0), Vec3(0.013, -1, 0), Vec3(0.013, 1, 0), Vec3(-1, 1, 0));
  ShadeOptions opt;
  opt.background = {255, 255, 255};
  opt.default_color = Vec3::Zero();
  const Camera cam = front_camera(32, 32);
  const Image one = render_rgb({&quad}, cam, opt, 1);
  const Image four = render_rgb({&quad}, cam, opt, 4);
  int partial = 0;
  for (int x = 0; x < 32; ++x) {
    const int v = four.at(x, 16, 0);
    partial += v > 5 && v < 250;
    EXPECT_TRUE(one.at(x, 16, 0) == 0 || one.at(x, 16, 0) == 255);
  }
  EXPECT_GE(partial, 1);
  EXPECT_THROW(render_rgb({&quad}, cam, opt, 0), InvalidInput);
}

}  // namespace
}  // namespace a3syn
