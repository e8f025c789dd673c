// Clip sampling with hand-computed values (glTF semantics, DESIGN.md 8).
#include "a3syn/rig/clip_sampling.h"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "a3syn/core/errors.h"

namespace a3syn {
namespace {

AnimationSampler sampler(std::vector<double> in, std::vector<double> out, int components, Interpolation i) {
  AnimationSampler s;
  s.input = std::move(in);
  s.output = std::move(out);
  s.components = components;
  s.interpolation = i;
  return s;
}

double rotation_distance(const Quat& a, const Quat& b) { return a.angularDistance(b); }

TEST(ClipSampling, SlerpTakesTheShorterArc) {
  const Quat q90(Eigen::AngleAxisd(std::numbers::pi / 2, Vec3::UnitZ()));
  // The second key is -q90: the same rotation on the other side of the quaternion sphere.
  const auto s = sampler({0, 1}, {0, 0, 0, 1, -q90.x(), -q90.y(), -q90.z(), -q90.w()}, 4, Interpolation::Linear);
  const auto v = sample_sampler(s, 0.5, true);
  const Quat q(v[3], v[0], v[1], v[2]);
  EXPECT_NEAR(q.norm(), 1.0, 1e-12);
  EXPECT_LT(rotation_distance(q, Quat(Eigen::AngleAxisd(std::numbers::pi / 4, Vec3::UnitZ()))), 1e-12);
  // Slerp, not lerp: a quarter of the way is 22.5 degrees exactly.
  const auto w = sample_sampler(s, 0.25, true);
  EXPECT_LT(rotation_distance(Quat(w[3], w[0], w[1], w[2]), Quat(Eigen::AngleAxisd(std::numbers::pi / 8, Vec3::UnitZ()))), 1e-12);
}

TEST(ClipSampling, StepHoldsTheEarlierKey) {
  const auto s = sampler({0, 1, 2}, {0, 10, 20}, 1, Interpolation::Step);
  EXPECT_EQ(sample_sampler(s, 0.5, false)[0], 0.0);
  EXPECT_EQ(sample_sampler(s, 1.0, false)[0], 10.0);
  EXPECT_EQ(sample_sampler(s, 1.999, false)[0], 10.0);
  EXPECT_EQ(sample_sampler(s, 2.0, false)[0], 20.0);
}

TEST(ClipSampling, LinearInterpolates) {
  const auto s = sampler({0, 2}, {0, 1, 2, 4, 5, 6}, 3, Interpolation::Linear);
  const auto v = sample_sampler(s, 0.5, false);
  EXPECT_DOUBLE_EQ(v[0], 1.0);
  EXPECT_DOUBLE_EQ(v[1], 2.0);
  EXPECT_DOUBLE_EQ(v[2], 3.0);
}

TEST(ClipSampling, CubicSplineScalesTangentsByTheInterval) {
  // Keys at t = 1 and 3 (dt = 2): (in, value, out) = (9, 0, 1) and (-1, 1, 9).
  const auto s = sampler({1, 3}, {9, 0, 1, -1, 1, 9}, 1, Interpolation::CubicSpline);
  // u = 0.5: h = (0.5, 0.125, 0.5, -0.125): 0 + 0.125*2*1 + 0.5*1 - 0.125*2*(-1) = 1.
  EXPECT_NEAR(sample_sampler(s, 2.0, false)[0], 1.0, 1e-12);
  // u = 0.25: h = (0.84375, 0.140625, 0.15625, -0.046875): 0.28125 + 0.15625 + 0.09375.
  EXPECT_NEAR(sample_sampler(s, 1.5, false)[0], 0.53125, 1e-12);
  // Outside the keys: the values, never the tangents.
  EXPECT_EQ(sample_sampler(s, 0.0, false)[0], 0.0);
  EXPECT_EQ(sample_sampler(s, 10.0, false)[0], 1.0);
}

TEST(ClipSampling, CubicRotationIsNormalised) {
  const Quat a(Eigen::AngleAxisd(0.2, Vec3::UnitX())), b(Eigen::AngleAxisd(1.4, Vec3::UnitX()));
  const auto s = sampler({0, 1}, {0, 0, 0, 0, a.x(), a.y(), a.z(), a.w(), 0, 0, 0, 0,  //
                                  0, 0, 0, 0, b.x(), b.y(), b.z(), b.w(), 0, 0, 0, 0},
                         4, Interpolation::CubicSpline);
  const auto v = sample_sampler(s, 0.5, true);
  EXPECT_NEAR(std::sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2] + v[3] * v[3]), 1.0, 1e-12);
  EXPECT_NEAR(v[1], 0.0, 1e-12);
}

TEST(ClipSampling, HoldsBeforeFirstAndAfterLastKey) {
  const auto s = sampler({1, 2}, {3, 4, 5, 6, 7, 8}, 3, Interpolation::Linear);
  EXPECT_EQ(sample_sampler(s, -5.0, false), (std::vector<double>{3, 4, 5}));
  EXPECT_EQ(sample_sampler(s, 9.0, false), (std::vector<double>{6, 7, 8}));
  const auto one = sampler({0.5}, {1, 2, 3}, 3, Interpolation::Linear);
  EXPECT_EQ(sample_sampler(one, 0.0, false), (std::vector<double>{1, 2, 3}));
}

TEST(ClipSampling, SampleClipSetsOnlyAnimatedChannels) {
  RiggedAsset a;
  a.source = "mem.glb";
  a.nodes.resize(3);
  a.nodes[0].translation = Vec3(1, 1, 1);
  a.nodes[1].scale = Vec3(2, 2, 2);
  a.nodes[2].has_matrix = true;
  a.nodes[2].matrix(0, 1) = 0.3;
  Clip c;
  c.name = "Move";
  c.samplers.push_back(sampler({0, 1}, {0, 0, 0, 2, 0, 0}, 3, Interpolation::Linear));
  c.samplers.push_back(sampler({0, 1}, {0, 0, 0, 1, 0, 0, 0, 1}, 4, Interpolation::Linear));
  c.channels = {{0, ChannelPath::Translation, 0}, {2, ChannelPath::Rotation, 1}};
  a.clips.push_back(c);
  const RigState s = sample_clip(a, "Move", 0.5);
  EXPECT_TRUE(s.locals[0].translation.isApprox(Vec3(1, 0, 0)));
  EXPECT_EQ(s.locals[1].scale, Vec3(2, 2, 2));  // untouched
  EXPECT_FALSE(s.locals[2].use_matrix);          // an animated node is TRS
  try {
    sample_clip(a, "Run", 0.0);
    ADD_FAILURE() << "no exception";
  } catch (const InvalidInput& e) {
    EXPECT_NE(std::string(e.what()).find("mem.glb: no clip named 'Run' (clips: Move)"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace a3syn
