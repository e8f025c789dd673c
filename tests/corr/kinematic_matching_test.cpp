// The kinematic repair on synthetic feature maps with a known answer: a three-bone chain whose
// parent moves by one shift and whose children move by others, the children's exact copies
// scattered far away (the decoys a plain match prefers) and noisy copies where they belong.
#include <gtest/gtest.h>

#include <algorithm>
#include <random>

#include "a3syn/core/errors.h"
#include "a3syn/corr/kinematic_matching.h"

using namespace a3syn;

namespace {

constexpr int kDim = 16;

void put(FeatureMap& m, int i, int j, const std::vector<float>& d) {
  std::copy(d.begin(), d.end(), m.at(i, j));
}

std::vector<float> unit(std::vector<float> d) {
  double n = 0;
  for (const float x : d) n += static_cast<double>(x) * x;
  for (float& x : d) x = static_cast<float>(x / std::sqrt(n));
  return d;
}

// Source: bone 0 at x 4-11, bone 1 at x 12-15, bone 2 at x 26-27 (rows 4-11), each cell a random
// descriptor. Target (region = the cells set): bone 0's copies moved 5 px right, bone 1's 9 px
// and bone 2's 13 px, the children's under noise; exact copies of the children's cells at
// shuffled cells of x 44-63, rows 0-31.
struct Chain {
  FeatureMap source, target;
  Image region{64, 32, 1, 0};
  std::vector<Vec2> points;
  std::vector<Vec2> truth;
  std::vector<int> bone;
  std::vector<int> parent = {-1, 0, 1};
  Chain() {
    for (FeatureMap* m : {&source, &target}) {
      m->width = 64;
      m->height = 32;
      m->dim = kDim;
      m->data.assign(m->cell_count() * kDim, 0.0f);
    }
    std::mt19937 rng(11);
    std::normal_distribution<float> g(0, 1);
    std::vector<std::pair<int, int>> far;
    for (int j = 0; j < 32; ++j)
      for (int i = 44; i < 64; ++i) far.push_back({i, j});
    std::shuffle(far.begin(), far.end(), rng);
    std::size_t next = 0;
    const auto random = [&] {
      std::vector<float> d(kDim);
      for (float& x : d) x = g(rng);
      return unit(d);
    };
    const int x0[3] = {4, 12, 26}, x1[3] = {12, 16, 28}, dx[3] = {5, 9, 13};
    for (int b = 0; b < 3; ++b)
      for (int j = 4; j < 12; ++j)
        for (int i = x0[b]; i < x1[b]; ++i) {
          const std::vector<float> d = random();
          put(source, i, j, d);
          points.push_back(cell_center(source, i, j));
          truth.push_back(cell_center(target, i + dx[b], j));
          bone.push_back(b);
          std::vector<float> noisy = d;
          if (b > 0) {
            for (float& x : noisy) x += 0.1f * g(rng);
            noisy = unit(noisy);
            const auto [fi, fj] = far[next++];
            put(target, fi, fj, d);
            region.at(fi, fj) = 255;
          }
          put(target, i + dx[b], j, noisy);
          region.at(i + dx[b], j) = 255;
        }
  }
  int near_truth(const std::vector<FeatureMatch>& m, int b) const {
    int n = 0;
    for (std::size_t k = 0; k < m.size(); ++k)
      n += bone[k] == b && m[k].kept && (m[k].pixel - truth[k]).norm() < 0.5;
    return n;
  }
};

FeatureMatchOptions options() {
  FeatureMatchOptions o;
  o.window = 0;  // the plain argmax: the cell centre itself
  o.kinematic_px = 5;
  o.kinematic_inlier_px = 1;
  return o;
}

}  // namespace

TEST(KinematicRepair, ChildrenFollowTheirParentsDownTheChain) {
  const Chain c;
  const FeatureMatchOptions o = options();
  const std::vector<FeatureMatch> first =
      match_features(c.source, c.points, c.target, &c.region, o);
  // The plain match: the parent right, every child point on its exact far copy.
  EXPECT_EQ(c.near_truth(first, 0), 64);
  EXPECT_EQ(c.near_truth(first, 1), 0);
  EXPECT_EQ(c.near_truth(first, 2), 0);
  const KinematicRepair r =
      kinematic_repair(c.source, c.points, {c.bone, c.parent}, c.target, &c.region, o, first);
  EXPECT_EQ(r.explained, 1);  // the parent only: the decoys are scattered
  EXPECT_EQ(r.repaired, 2);
  EXPECT_EQ(r.recovered, 2);
  EXPECT_EQ(c.near_truth(r.matches, 0), 64);  // untouched
  EXPECT_EQ(c.near_truth(r.matches, 1), 32);  // 4 px from the parent's prediction
  // 8 px from the parent's prediction, out of reach; 4 px from bone 1's, once it is repaired.
  EXPECT_EQ(c.near_truth(r.matches, 2), 16);
  // Bone 2 hung from the parent directly: never reached.
  const std::vector<int> flat = {-1, 0, 0};
  const KinematicRepair s =
      kinematic_repair(c.source, c.points, {c.bone, flat}, c.target, &c.region, o, first);
  EXPECT_EQ(s.recovered, 1);
  EXPECT_EQ(c.near_truth(s.matches, 1), 32);
  int moved = 0;  // bone 2 is not explained: its first matches stay
  for (std::size_t k = 0; k < first.size(); ++k)
    moved += c.bone[k] == 2 && s.matches[k].pixel != first[k].pixel;
  EXPECT_EQ(moved, 0);
}

TEST(KinematicRepair, NothingToCarryFromWithoutAnExplainedAncestor) {
  const Chain c;
  const FeatureMatchOptions o = options();
  const std::vector<FeatureMatch> first =
      match_features(c.source, c.points, c.target, &c.region, o);
  // Bone 0 a child of bone 2: the roots are bones 1 and 2's chain, neither explained.
  const std::vector<int> upside = {2, -1, 1};
  const KinematicRepair r =
      kinematic_repair(c.source, c.points, {c.bone, upside}, c.target, &c.region, o, first);
  EXPECT_EQ(r.repaired, 0);
  for (std::size_t k = 0; k < first.size(); ++k) EXPECT_EQ(r.matches[k].pixel, first[k].pixel);
}

TEST(KinematicRepair, BadInput) {
  const Chain c;
  const FeatureMatchOptions o = options();
  const std::vector<FeatureMatch> first =
      match_features(c.source, c.points, c.target, &c.region, o);
  const auto run = [&](const std::vector<int>& bone, const std::vector<int>& parent,
                       const FeatureMatchOptions& q, std::size_t n) {
    std::vector<FeatureMatch> f = first;
    f.resize(n);
    return kinematic_repair(c.source, c.points, {bone, parent}, c.target, &c.region, q, f);
  };
  EXPECT_THROW(run(c.bone, {1, 2, 0}, o, first.size()), InvalidInput);   // a cycle
  EXPECT_THROW(run(c.bone, {-1, 7, 0}, o, first.size()), InvalidInput);  // no such bone
  std::vector<int> bad = c.bone;
  bad[3] = 3;
  EXPECT_THROW(run(bad, c.parent, o, first.size()), InvalidInput);
  EXPECT_THROW(run(c.bone, c.parent, o, 5), InvalidInput);
  FeatureMatchOptions q = o;
  q.kinematic_px = 0;
  EXPECT_THROW(run(c.bone, c.parent, q, first.size()), InvalidInput);
  q = o;
  q.kinematic_inlier_px = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THROW(run(c.bone, c.parent, q, first.size()), InvalidInput);
}

// The expected targets centre the guided search per point: an exact copy 40 px away is found
// when the expectation is there, the in-place copy when it is at the point.
TEST(FeatureMatching, ExpectedTargetsCentreTheGuidedSearch) {
  const Chain c;
  FeatureMatchOptions o = options();
  o.search_px = 2;
  std::vector<Vec2> at_truth = c.truth, shifted = c.points;
  const std::vector<FeatureMatch> m =
      match_features(c.source, c.points, c.target, &c.region, o, &at_truth);
  for (int b = 0; b < 3; ++b) EXPECT_EQ(c.near_truth(m, b), b == 0 ? 64 : b == 1 ? 32 : 16);
  for (Vec2& p : shifted) p.x() += 40;  // bone 0 expected 40 px right of its copies
  const std::vector<FeatureMatch> none =
      match_features(c.source, c.points, c.target, &c.region, o, &shifted);
  EXPECT_EQ(c.near_truth(none, 0), 0);
  at_truth.pop_back();
  EXPECT_THROW(match_features(c.source, c.points, c.target, &c.region, o, &at_truth), InvalidInput);
  shifted[0].x() = std::numeric_limits<double>::infinity();
  EXPECT_THROW(match_features(c.source, c.points, c.target, &c.region, o, &shifted), InvalidInput);
}
