#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>

#include "a3syn/core/errors.h"
#include "a3syn/core/png_io.h"
#include "a3syn/render/grid.h"
#include "a3syn/render/mask.h"
#include "support/shared_data.h"

namespace a3syn {
namespace {

Image pattern(int w, int h, int c, int seed) {
  Image im(w, h, c);
  for (std::size_t i = 0; i < im.data.size(); ++i)
    im.data[i] = static_cast<std::uint8_t>((i * 37 + seed * 11) % 256);
  return im;
}

TEST(Png, RoundTripEveryChannelCount) {
  for (int c = 1; c <= 4; ++c) {
    const Image a = pattern(13, 7, c, c);
    const Image b = decode_png(encode_png(a));
    EXPECT_EQ(b.width, 13);
    EXPECT_EQ(b.height, 7);
    EXPECT_EQ(b.channels, c);
    EXPECT_EQ(a.data, b.data);
  }
  const auto path = std::filesystem::path(test::binary_dir()) / "render_png_test.png";
  write_png(path, pattern(5, 6, 3, 0));
  EXPECT_EQ(read_png(path).data, pattern(5, 6, 3, 0).data);
  std::filesystem::remove(path);
}

TEST(Png, BadInput) {
  EXPECT_THROW(decode_png({1, 2, 3}), InvalidInput);
  std::vector<std::uint8_t> truncated = encode_png(pattern(20, 20, 3, 1));
  truncated.resize(truncated.size() / 2);
  EXPECT_THROW(decode_png(truncated), InvalidInput);
  EXPECT_THROW(encode_png(Image()), InvalidInput);
  EXPECT_THROW(read_png("/nonexistent/a3syn.png"), IoError);
  EXPECT_THROW(Image(-1, 3, 1), InvalidInput);
  EXPECT_THROW(Image(3, 3, 5), InvalidInput);
}

TEST(Grid, TileRowMajorAndUntile) {
  std::array<Image, 4> four;
  for (int i = 0; i < 4; ++i) four[i] = Image(6, 4, 3, static_cast<std::uint8_t>(10 * (i + 1)));
  const Image g = tile_2x2(four);
  ASSERT_EQ(g.width, 12);
  ASSERT_EQ(g.height, 8);
  EXPECT_EQ(g.at(0, 0), 10);   // 0 top-left
  EXPECT_EQ(g.at(11, 0), 20);  // 1 top-right
  EXPECT_EQ(g.at(0, 7), 30);   // 2 bottom-left
  EXPECT_EQ(g.at(11, 7), 40);  // 3 bottom-right
  std::array<Image, 4> p;
  for (int i = 0; i < 4; ++i) p[i] = pattern(6, 4, 1, i);
  const std::array<Image, 4> back = untile_2x2(tile_2x2(p));
  for (int i = 0; i < 4; ++i) EXPECT_EQ(back[i].data, p[i].data) << i;
  four[3] = Image(5, 4, 3);
  EXPECT_THROW(tile_2x2(four), InvalidInput);
  EXPECT_THROW(untile_2x2(Image(5, 4, 1)), InvalidInput);
  EXPECT_THROW(untile_2x2(Image()), InvalidInput);
}

TEST(Mask, DilationIsAEuclideanDisc) {
  Image m(41, 37, 1);
  m.at(20, 18) = 255;
  m.at(3, 3) = 200;
  const double r = 6.5;
  const Image d = dilate_mask(m, r);
  for (int y = 0; y < 37; ++y)
    for (int x = 0; x < 41; ++x) {
      const double d1 = std::hypot(x - 20, y - 18), d2 = std::hypot(x - 3, y - 3);
      EXPECT_EQ(d.at(x, y), std::min(d1, d2) <= r ? 255 : 0) << x << "," << y;
    }
  // radius 0 only binarises; an empty mask stays empty.
  const Image z = dilate_mask(m, 0);
  EXPECT_EQ(z.at(3, 3), 255);
  EXPECT_EQ(z.at(4, 3), 0);
  for (std::uint8_t v : dilate_mask(Image(8, 8, 1), 3).data) EXPECT_EQ(v, 0);
  EXPECT_DOUBLE_EQ(default_dilation_radius(512, 640), 0.15 * 512);
  EXPECT_THROW(dilate_mask(Image(4, 4, 3), 1), InvalidInput);
  EXPECT_THROW(dilate_mask(m, -1), InvalidInput);
}

}  // namespace
}  // namespace a3syn
