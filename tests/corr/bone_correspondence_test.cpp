#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>

#include "a3syn/core/errors.h"
#include "a3syn/corr/bone_correspondence.h"

namespace a3syn {
namespace {

// Ten vertices: 0-5 on bone 0, 6-8 on bone 1, 9 on no bone.
const std::vector<int> kVertexBone = {0, 0, 0, 0, 0, 0, 1, 1, 1, -1};

TEST(BoneCorrespondence, ArgmaxBoneMeansAndScoreFilter) {
  std::vector<VertexMatch> m;
  for (int v = 0; v < 10; ++v) m.push_back({v, Vec2(v, 2.0 * v), 1.0, -1});
  m[2].score = 0.2;  // below tau
  BoneCorrespondenceOptions o;
  o.std_factor = 1e9;  // no outlier filter here
  const BoneCorrespondence c = bone_correspondence(kVertexBone, 2, m, o);
  ASSERT_EQ(c.clusters.size(), 2u);
  EXPECT_EQ(c.dropped_score, 1);
  EXPECT_EQ(c.unassigned, 1);
  EXPECT_EQ(c.clusters[0].bone, 0);
  EXPECT_EQ(c.clusters[0].vertices, (std::vector<int>{0, 1, 3, 4, 5}));
  EXPECT_NEAR(c.clusters[0].target.x(), (0 + 1 + 3 + 4 + 5) / 5.0, 1e-12);
  EXPECT_NEAR(c.clusters[1].target.y(), 2.0 * 7, 1e-12);
}

TEST(BoneCorrespondence, ExplicitBoneOverridesArgmax) {
  std::vector<VertexMatch> m = {{0, Vec2(1, 1), 1.0, 1}, {6, Vec2(3, 3), 1.0, -1}};
  const BoneCorrespondence c = bone_correspondence(kVertexBone, 2, m);
  ASSERT_EQ(c.clusters.size(), 1u);
  EXPECT_EQ(c.clusters[0].bone, 1);
  EXPECT_EQ(c.clusters[0].vertices.size(), 2u);
}

TEST(BoneCorrespondence, OneStandardDeviationDropsFarMatches) {
  // Many close matches around (100, 100) and a few far ones on one bone.
  std::vector<int> vb(60, 0);
  std::mt19937 rng(3);
  std::normal_distribution<double> n(0.0, 2.0);
  std::vector<VertexMatch> m;
  for (int v = 0; v < 50; ++v) m.push_back({v, Vec2(100 + n(rng), 100 + n(rng)), 1.0, -1});
  for (int v = 50; v < 60; ++v) m.push_back({v, Vec2(400 + 5 * v, 20), 1.0, -1});
  BoneCorrespondenceOptions one;
  one.filter_passes = 1;
  const BoneCorrespondence c1 = bone_correspondence(vb, 1, m, one);
  ASSERT_EQ(c1.clusters.size(), 1u);
  for (int v : c1.clusters[0].vertices) EXPECT_LT(v, 50) << "far match " << v << " kept";
  EXPECT_GE(c1.dropped_outlier, 10);
  EXPECT_LT((c1.clusters[0].target - Vec2(100, 100)).norm(), 2.0);
  // The second pass drops more of the spread but keeps the centre.
  const BoneCorrespondence c2 = bone_correspondence(vb, 1, m);
  EXPECT_GT(c2.dropped_outlier, c1.dropped_outlier);
  EXPECT_LT((c2.clusters[0].target - Vec2(100, 100)).norm(), 2.0);
}

TEST(BoneCorrespondence, BadInputIsRejectedWithClearMessages) {
  auto expect_invalid = [](const std::vector<VertexMatch>& m, const std::string& part) {
    try {
      bone_correspondence(kVertexBone, 2, m);
      ADD_FAILURE() << "no error for " << part;
    } catch (const InvalidInput& e) {
      EXPECT_NE(std::string(e.what()).find(part), std::string::npos) << e.what();
    }
  };
  expect_invalid({}, "no matches");
  expect_invalid({{12, Vec2(1, 1), 1.0, -1}}, "out of range");
  expect_invalid({{1, Vec2(std::numeric_limits<double>::quiet_NaN(), 1), 1.0, -1}}, "not a finite");
  expect_invalid({{1, Vec2(1, 1), 1.0, 5}}, "bone 5 does not exist");
  expect_invalid({{1, Vec2(1, 1), 1.0, -1}, {1, Vec2(2, 2), 1.0, -1}}, "listed twice");
}

}  // namespace
}  // namespace a3syn
