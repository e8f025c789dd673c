#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>

#include "a3syn/core/errors.h"
#include "a3syn/core/random_vec.h"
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
  // The paper's filter (mean centre, one pass) already drops the far ones.
  const BoneCorrespondence c0 = bone_correspondence(vb, 1, m);
  ASSERT_EQ(c0.clusters.size(), 1u);
  for (int v : c0.clusters[0].vertices) EXPECT_LT(v, 50) << "far match " << v << " kept";
  EXPECT_LT((c0.clusters[0].target - Vec2(100, 100)).norm(), 2.0);
  BoneCorrespondenceOptions one = robust_correspondence_options();
  one.filter_passes = 1;
  const BoneCorrespondence c1 = bone_correspondence(vb, 1, m, one);
  ASSERT_EQ(c1.clusters.size(), 1u);
  for (int v : c1.clusters[0].vertices) EXPECT_LT(v, 50) << "far match " << v << " kept";
  EXPECT_GE(c1.dropped_outlier, 10);
  EXPECT_LT((c1.clusters[0].target - Vec2(100, 100)).norm(), 2.0);
  // The robust preset's second pass drops more of the spread but keeps the centre.
  const BoneCorrespondence c2 = bone_correspondence(vb, 1, m, robust_correspondence_options());
  EXPECT_GT(c2.dropped_outlier, c1.dropped_outlier);
  EXPECT_LT((c2.clusters[0].target - Vec2(100, 100)).norm(), 2.0);
}

TEST(BoneCorrespondence, MedianCentreResistsRandomPixels) {
  // 70 matches tight around (60, 60) and 30 at uniformly random pixels of a 512 image: the
  // mean is dragged towards the image centre, the median stays on the bone.
  std::vector<int> vb(100, 0);
  std::mt19937 rng(5);
  std::normal_distribution<double> n(0.0, 3.0);
  std::uniform_real_distribution<double> uni(0.0, 512.0);
  std::vector<VertexMatch> m;
  for (int v = 0; v < 70; ++v) m.push_back({v, Vec2(60 + n(rng), 60 + n(rng)), 1.0, -1});
  for (int v = 70; v < 100; ++v) m.push_back({v, random_vec2(uni, rng), 1.0, -1});
  BoneCorrespondenceOptions mean;
  mean.center = FilterCenter::mean;
  mean.filter_passes = 1;
  BoneCorrespondenceOptions median = mean;
  median.center = FilterCenter::median;
  const BoneCorrespondence a = bone_correspondence(vb, 1, m, mean);
  const BoneCorrespondence b = bone_correspondence(vb, 1, m, median);
  ASSERT_EQ(a.clusters.size(), 1u);
  ASSERT_EQ(b.clusters.size(), 1u);
  auto outliers_kept = [](const BoneCluster& c) {
    int k = 0;
    for (int v : c.vertices) k += v >= 70 ? 1 : 0;
    return k;
  };
  const double ea = (a.clusters[0].target - Vec2(60, 60)).norm();
  const double eb = (b.clusters[0].target - Vec2(60, 60)).norm();
  EXPECT_LT(eb, ea) << "mean-centred error " << ea;
  EXPECT_LT(outliers_kept(b.clusters[0]), outliers_kept(a.clusters[0]));
  // The robust preset (median, two passes) ends on the bone.
  const BoneCorrespondence d = bone_correspondence(vb, 1, m, robust_correspondence_options());
  EXPECT_LT((d.clusters[0].target - Vec2(60, 60)).norm(), 3.0);
}

TEST(BoneCorrespondence, MedianScaleAndMinimumCount) {
  // Median distance as the scale: about half the points fall inside it.
  std::vector<int> vb = {0, 0, 0, 0, 0, 1};
  std::vector<VertexMatch> m;
  for (int v = 0; v < 5; ++v) m.push_back({v, Vec2(10.0 * v, 0), 1.0, -1});
  m.push_back({5, Vec2(7, 7), 1.0, -1});  // bone 1: a single match
  BoneCorrespondenceOptions o = robust_correspondence_options();
  o.scale = FilterScale::median;
  o.filter_passes = 1;
  const BoneCorrespondence c = bone_correspondence(vb, 2, m, o);
  // Centre 20, distances 20 10 0 10 20, median 10: the two ends go.
  ASSERT_EQ(c.clusters.size(), 1u) << "the robust preset leaves the one-match bone out";
  EXPECT_EQ(c.clusters[0].vertices, (std::vector<int>{1, 2, 3}));
  EXPECT_EQ(c.dropped_small, 1);
  o.min_vertices = 1;  // the paper's value
  EXPECT_EQ(bone_correspondence(vb, 2, m, o).clusters.size(), 2u);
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
