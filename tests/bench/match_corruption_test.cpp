// The corruption kernels of the cases bench (bench/match_corruption.h) on hand-made matches.
#include "a3syn/bench/match_corruption.h"

#include <gtest/gtest.h>

#include <cmath>

namespace a3syn {
namespace {

TEST(MatchCorruption, LeftRightPartnersByName) {
  const std::vector<std::string> names = {
      "Ear1.L",          "Ear1.R",           "Head",  "FootL", "FootR",
      "b_LeftLeg01_015", "b_RightLeg01_019", "Tail1", "Hips"};
  const std::vector<int> p = left_right_partners(names);
  EXPECT_EQ(p[0], 1);
  EXPECT_EQ(p[1], 0);
  EXPECT_EQ(p[2], -1);
  EXPECT_EQ(p[3], 4);
  EXPECT_EQ(p[4], 3);
  EXPECT_EQ(p[5], 6);
  EXPECT_EQ(p[6], 5);
  EXPECT_EQ(p[7], -1);
  EXPECT_EQ(p[8], -1);  // no "HipsR" beside it
}

TEST(MatchCorruption, SwapLimbsMovesEachSideToTheOther) {
  // Bone 0 (left) matched around (10, 10), bone 1 (right) around (50, 20), bone 2 alone.
  std::vector<VertexMatch> m = {{0, {9, 10}, 1, -1},
                                {1, {11, 10}, 1, -1},
                                {2, {50, 19}, 1, -1},
                                {3, {50, 21}, 1, -1},
                                {4, {0, 0}, 1, -1}};
  const std::vector<int> vertex_bone = {0, 0, 1, 1, 2};
  std::mt19937 rng(1);
  EXPECT_EQ(swap_limbs(m, vertex_bone, {1, 0, -1}, 1.0, rng), 1);
  EXPECT_NEAR(m[0].pixel.x(), 49, 1e-12);
  EXPECT_NEAR(m[1].pixel.y(), 20, 1e-12);
  EXPECT_NEAR(m[2].pixel.x(), 10, 1e-12);
  EXPECT_NEAR(m[3].pixel.y(), 11, 1e-12);
  EXPECT_EQ(m[4].pixel, Vec2(0, 0));
  std::mt19937 rng2(1);
  std::vector<VertexMatch> same = m;
  EXPECT_EQ(swap_limbs(same, vertex_bone, {1, 0, -1}, 0.0, rng2), 0);
  EXPECT_EQ(same[0].pixel, m[0].pixel);
}

TEST(MatchCorruption, MirrorPutsTheHeadWhereTheTailWas) {
  // A body along image x: tail vertices at x = 0, head vertices at x = 100, one in between.
  VertexPixels v;
  std::vector<double> along;
  for (int i = 0; i < 8; ++i) {
    const bool head = i >= 4;
    v.pixel.push_back(Vec2(head ? 100 : 0, 10 + i % 4));
    v.visible.push_back(1);
    along.push_back(head ? 1.0 + i : -1.0 - i);
  }
  v.pixel.push_back(Vec2(70, 5));
  v.visible.push_back(1);
  along.push_back(0.0);
  ASSERT_TRUE(mirror_head_to_tail(v, along));
  EXPECT_NEAR(v.pixel[0].x(), 100, 1e-9);
  EXPECT_NEAR(v.pixel[7].x(), 0, 1e-9);
  EXPECT_NEAR(v.pixel[8].x(), 30, 1e-9);
  EXPECT_NEAR(v.pixel[8].y(), 5, 1e-9);
  // Seen end-on (both ends on one pixel): nothing to mirror.
  VertexPixels end_on;
  end_on.pixel.assign(8, Vec2(5, 5));
  end_on.visible.assign(8, 1);
  EXPECT_FALSE(mirror_head_to_tail(end_on, std::vector<double>(along.begin(), along.end() - 1)));
}

TEST(MatchCorruption, OutliersLandOnThePoolOrInTheImage) {
  std::vector<VertexMatch> m(2000, VertexMatch{0, {-5, -5}, 1, -1});
  std::mt19937 rng(3);
  const std::vector<Vec2> pool = {{1, 2}, {3, 4}};
  move_to_random_pixels(m, 0.25, 64, 64, pool, rng);
  int moved = 0;
  for (const VertexMatch& x : m)
    if (x.pixel != Vec2(-5, -5)) {
      ++moved;
      EXPECT_TRUE(x.pixel == pool[0] || x.pixel == pool[1]);
    }
  EXPECT_NEAR(moved / 2000.0, 0.25, 0.04);
  std::vector<VertexMatch> u(500, VertexMatch{0, {-5, -5}, 1, -1});
  move_to_random_pixels(u, 1.0, 64, 32, {}, rng);
  for (const VertexMatch& x : u) {
    EXPECT_GE(x.pixel.x(), 0);
    EXPECT_LT(x.pixel.x(), 64);
    EXPECT_LT(x.pixel.y(), 32);
  }
}

TEST(MatchCorruption, JitterHasTheGivenSpread) {
  std::vector<VertexMatch> m(4000, VertexMatch{0, {100, 100}, 1, -1});
  std::mt19937 rng(5);
  jitter_pixels(m, 2.0, rng);
  double s = 0;
  for (const VertexMatch& x : m) s += (x.pixel - Vec2(100, 100)).squaredNorm();
  EXPECT_NEAR(std::sqrt(s / (2 * m.size())), 2.0, 0.1);
}

}  // namespace
}  // namespace a3syn
