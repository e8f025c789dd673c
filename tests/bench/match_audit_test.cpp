// The match audit (bench/match_audit.h) on hand-made matches: a shifted bone's error, a
// left/right swap and matches off the object are told apart.
#include <gtest/gtest.h>

#include "a3syn/bench/match_audit.h"
#include "a3syn/bench/match_corruption.h"

using namespace a3syn;

TEST(MatchAudit, TellsABiasFromASwapAndFromMatchesOffTheObject) {
  const std::vector<std::string> names = {"body", "leg.L", "leg.R"};
  const std::vector<int> partner = left_right_partners(names);
  const Vec2 centre[3] = {Vec2(100, 100), Vec2(60, 150), Vec2(140, 150)};
  std::vector<int> vertex_bone;
  VertexPixels proposal;
  std::vector<Vec2> ours;
  std::vector<VertexMatch> exact;
  for (int b = 0; b < 3; ++b)
    for (int k = 0; k < 10; ++k) {
      const Vec2 p = centre[b] + Vec2(k % 5 - 2, k / 5 * 2 - 1);
      exact.push_back({static_cast<int>(vertex_bone.size()), p, 1.0, -1});
      vertex_bone.push_back(b);
      proposal.pixel.push_back(p);
      proposal.visible.push_back(1);
      ours.push_back(p - Vec2(5, 0));
    }
  std::vector<VertexMatch> found = exact;
  for (VertexMatch& m : found) {
    const int b = vertex_bone[static_cast<std::size_t>(m.vertex)];
    if (b == 0) m.pixel += Vec2(3, 0);
    if (b == 1) m.pixel += centre[2] - centre[1];  // the two legs swapped
    if (b == 2) m.pixel += centre[1] - centre[2];
  }
  const std::vector<BoneAudit> a =
      audit_bones(vertex_bone, 3, partner, found, exact, proposal, ours, 512, {});
  ASSERT_EQ(a.size(), 3u);
  EXPECT_NEAR(a[0].error, 3.0, 1e-9);
  EXPECT_NEAR(a[0].motion, 5.0, 1e-9);
  EXPECT_FALSE(a[0].swapped);
  EXPECT_EQ(a[0].off_object, 0.0);
  for (int b : {1, 2}) {
    EXPECT_NEAR(a[b].error, 80.0, 1e-9);
    EXPECT_TRUE(a[b].swapped);
  }
  // The body matched into the empty corner: off the object, not a swap (it has no partner).
  for (VertexMatch& m : found)
    if (vertex_bone[static_cast<std::size_t>(m.vertex)] == 0) m.pixel += Vec2(300, 300);
  const std::vector<BoneAudit> off =
      audit_bones(vertex_bone, 3, partner, found, exact, proposal, ours, 512, {});
  EXPECT_EQ(off[0].off_object, 1.0);
  EXPECT_FALSE(off[0].swapped);

  nlohmann::json view = {{"side", 512}, {"bones", nlohmann::json::array()}};
  for (const BoneAudit& b : off)
    view["bones"].push_back({{"error_px", b.error},
                             {"motion_px", b.motion},
                             {"swapped", b.swapped},
                             {"off_object", b.off_object}});
  const nlohmann::json s = audit_summary(nlohmann::json::array({view}));
  EXPECT_EQ(s["bones"], 3);
  EXPECT_EQ(s["gross"], 3);
  EXPECT_EQ(s["gross_swapped"], 2);
  EXPECT_EQ(s["gross_off_object"], 1);
}

TEST(MatchAudit, FitErrorIsOverTheMatchersOwnVertices) {
  // One long bone of 20 vertices along x; the matcher keeps (and matches exactly) only the
  // front half: its target is off the exact filter's (over all 20) by half the bone, but the
  // fit, which moves the mean projection of the same 10 vertices, sees no error.
  std::vector<int> vertex_bone(20, 0);
  VertexPixels proposal;
  std::vector<Vec2> ours;
  std::vector<VertexMatch> exact, found;
  for (int v = 0; v < 20; ++v) {
    const Vec2 p(100 + 10 * v, 200);
    proposal.pixel.push_back(p);
    proposal.visible.push_back(1);
    ours.push_back(p - Vec2(0, 8));
    exact.push_back({v, p, 1.0, -1});
    if (v < 10) found.push_back({v, p, 1.0, -1});
  }
  BoneCorrespondenceOptions keep_all;
  keep_all.std_factor = 1e9;  // no deviation filter: the halves stay as given
  const std::vector<BoneAudit> a =
      audit_bones(vertex_bone, 1, {}, found, exact, proposal, ours, 512, keep_all);
  ASSERT_EQ(a.size(), 1u);
  EXPECT_NEAR(a[0].error, 50.0, 1e-9);  // mean x 145 against 195
  EXPECT_NEAR(a[0].fit_error, 0.0, 1e-9);
  EXPECT_NEAR((a[0].ours - Vec2(145, 192)).norm(), 0.0, 1e-9);
  EXPECT_NEAR((a[0].truth - Vec2(145, 200)).norm(), 0.0, 1e-9);
  // A shift of the found matches shows in both; none of its vertices visible: no fit error.
  for (VertexMatch& m : found) m.pixel += Vec2(0, 6);
  EXPECT_NEAR(
      audit_bones(vertex_bone, 1, {}, found, exact, proposal, ours, 512, keep_all)[0].fit_error,
      6.0, 1e-9);
  for (int v = 0; v < 10; ++v) proposal.visible[static_cast<std::size_t>(v)] = 0;
  EXPECT_EQ(
      audit_bones(vertex_bone, 1, {}, found, exact, proposal, ours, 512, keep_all)[0].fit_error,
      -1.0);
}
