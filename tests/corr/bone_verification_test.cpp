#include "a3syn/corr/bone_verification.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "a3syn/core/errors.h"
#include "a3syn/corr/bone_correspondence.h"

namespace a3syn {
namespace {

// Rotation by 30 degrees, scale 0.9, shift (40, -25) about the origin.
Vec2 moved(const Vec2& s) {
  const double c = 0.9 * std::cos(0.5236), si = 0.9 * std::sin(0.5236);
  return Vec2(c * s.x() - si * s.y() + 40, si * s.x() + c * s.y() - 25);
}

// n sources on a 60 x 20 px bone; the first `good` matched by moved(), the rest at random
// pixels of a 512 px image.
void bone_matches(int n, int good, std::vector<Vec2>& s, std::vector<Vec2>& t, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> x(100, 160), y(200, 220), any(0, 512);
  for (int i = 0; i < n; ++i) {
    s.emplace_back(x(rng), y(rng));
    t.push_back(i < good ? moved(s.back()) : Vec2(any(rng), any(rng)));
  }
}

BoneVerificationOptions on(double px) {
  BoneVerificationOptions o;
  o.inlier_px = px;
  return o;
}

TEST(BoneVerification, KeepsTheMatchesOfOneSimilarityAmongRandomOnes) {
  std::vector<Vec2> s, t;
  bone_matches(50, 20, s, t, 7);  // 60% of the matches are random
  const SimilarityFit f = similarity_inliers(s, t, on(4));
  ASSERT_TRUE(f.found);
  int good = 0;
  for (int i : f.inliers) good += i < 20;
  EXPECT_EQ(good, 20);
  EXPECT_LE(f.inliers.size(), 21u) << "random matches rarely fall within 4 px of the map";
  EXPECT_LT((f.map(Vec2(130, 210)) - moved(Vec2(130, 210))).norm(), 0.5);
}

TEST(BoneVerification, DropsABoneWhoseMatchesAgreeOnNoMap) {
  std::vector<Vec2> s, t;
  bone_matches(30, 0, s, t, 8);  // all random
  EXPECT_FALSE(similarity_inliers(s, t, on(4)).found);
  // Every match collapsed onto one cell: the map would shrink the bone to a point.
  for (std::size_t i = 0; i < t.size(); ++i) t[i] = Vec2(300, 300) + 0.01 * (s[i] - Vec2(130, 210));
  EXPECT_FALSE(similarity_inliers(s, t, on(4)).found);
  BoneVerificationOptions loose = on(4);
  loose.max_scale = 1e6;
  EXPECT_TRUE(similarity_inliers(s, t, loose).found) << "only the scale limit refused it";
}

TEST(BoneVerification, RefusesBadInput) {
  std::vector<Vec2> s(3, Vec2::Zero()), t(2, Vec2::Zero());
  EXPECT_THROW(similarity_inliers(s, t, on(4)), InvalidInput);
  t.resize(3);
  BoneVerificationOptions o = on(4);
  o.min_inliers = 1;
  EXPECT_THROW(similarity_inliers(s, t, o), InvalidInput);
}

TEST(BoneVerification, TheJointCheckKeepsTheLargestAttachedSet) {
  // A chain 0 - 1 - 2 with a side branch 3 on bone 0; joints at x = 0, 10, 20 and (5, 5).
  BoneJoints2D k{{-1, 0, 1, 0}, {Vec2(0, 0), Vec2(10, 0), Vec2(20, 0), Vec2(5, 5)}};
  Similarity2D same;  // identity
  Similarity2D off = same;
  off.shift = Vec2(0, 60);  // bone 2 matched 60 px away: its joint with 1 breaks
  const std::vector<const Similarity2D*> maps = {&same, &same, &off, &same};
  const std::vector<bool> keep = joined_bones(k, maps, {10, 10, 30, 10}, 25);
  EXPECT_EQ(keep, (std::vector<bool>{true, true, false, true}));
  // Without bone 1's map, bone 2 is compared with its nearest mapped ancestor, bone 0.
  const std::vector<const Similarity2D*> gap = {&same, nullptr, &same, &off};
  EXPECT_EQ(joined_bones(k, gap, {10, 0, 10, 15}, 25),
            (std::vector<bool>{true, false, true, false}))
      << "bones 0 and 2 are one set of weight 20, the detached bone 3 weighs 15";
  // Sets weigh their inliers: a detached bone heavier than the rest wins.
  EXPECT_EQ(joined_bones(k, gap, {10, 0, 10, 30}, 25),
            (std::vector<bool>{false, false, false, true}));
}

TEST(BoneVerification, BoneCorrespondenceDropsTheUnverifiedBone) {
  // Bone 0: 30 vertices moved by one similarity; bone 1: 30 vertices matched at random.
  std::vector<Vec2> s0, t0, s1, t1;
  bone_matches(30, 30, s0, t0, 1);
  bone_matches(30, 0, s1, t1, 2);
  std::vector<int> vertex_bone(60, 0);
  std::vector<Vec2> source(60);
  std::vector<VertexMatch> m;
  for (int v = 0; v < 60; ++v) {
    vertex_bone[v] = v < 30 ? 0 : 1;
    source[v] = v < 30 ? s0[v] : s1[v - 30];
    m.push_back({v, v < 30 ? t0[v] : t1[v - 30], 1.0, -1});
  }
  BoneCorrespondenceOptions o = robust_correspondence_options();
  const BoneCorrespondence plain = bone_correspondence(vertex_bone, 2, m, o);
  EXPECT_EQ(plain.clusters.size(), 2u) << "the deviation filter keeps a random bone's middle";
  o.verify = on(4);
  EXPECT_THROW(bone_correspondence(vertex_bone, 2, m, o), InvalidInput) << "no source pixels";
  const BoneCorrespondence v = bone_correspondence(vertex_bone, 2, m, o, {&source, nullptr});
  ASSERT_EQ(v.clusters.size(), 1u);
  EXPECT_EQ(v.clusters[0].bone, 0);
  EXPECT_GE(v.dropped_geometry, 30);
  o.verify.joint_px = 25;
  EXPECT_THROW(bone_correspondence(vertex_bone, 2, m, o, {&source, nullptr}), InvalidInput)
      << "the joint check without a skeleton";
}

}  // namespace
}  // namespace a3syn
