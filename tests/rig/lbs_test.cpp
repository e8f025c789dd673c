// Forward kinematics and linear blend skinning on rigs built in code.
#include "a3syn/rig/lbs.h"

#include <gtest/gtest.h>

#include <cmath>
#include <numbers>
#include <random>

#include "a3syn/core/errors.h"
#include "a3syn/core/random_vec.h"
#include "a3syn/rig/forward_kinematics.h"

namespace a3syn {
namespace {

Quat axis_angle(double angle, const Vec3& axis) {
  return Quat(Eigen::AngleAxisd(angle, axis.normalized()));
}

//! Node 0 carries the mesh (with a transform skinning must ignore); joints 1 -> 2 -> 3, a
//! chain with rest rotations and a non-uniform scale; inverse binds of the rest pose.
RiggedAsset chain_asset() {
  RiggedAsset a;
  a.nodes.resize(4);
  a.nodes[0].name = "carrier";
  a.nodes[0].mesh = 0;
  a.nodes[0].skin = 0;
  a.nodes[0].translation = Vec3(50, 0, 0);
  a.nodes[1].name = "root";
  a.nodes[1].translation = Vec3(0.5, 0, 0);
  a.nodes[1].rotation = axis_angle(0.4, Vec3::UnitZ());
  a.nodes[1].children = {2};
  a.nodes[2].name = "mid";
  a.nodes[2].parent = 1;
  a.nodes[2].translation = Vec3(0, 1, 0);
  a.nodes[2].rotation = axis_angle(0.3, Vec3(1, 0, 1));
  a.nodes[2].scale = Vec3(1, 1.5, 0.8);
  a.nodes[2].children = {3};
  a.nodes[3].name = "tip";
  a.nodes[3].parent = 2;
  a.nodes[3].translation = Vec3(0, 1, 0);
  a.roots = {0, 1};
  Primitive p;
  p.influences_per_vertex = 4;
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(-1, 1);
  for (int v = 0; v < 30; ++v) {
    const Vec3 r = random_vec3(u, rng);
    p.positions.emplace_back(r.x(), 1.5 + 1.5 * r.y(), r.z());
    // Two or three joints per vertex, weights not summing to one (the rig normalises).
    const float w0 = static_cast<float>(0.2 + 0.5 * (u(rng) + 1)),
                w1 = static_cast<float>(0.1 + 0.3 * (u(rng) + 1));
    const float w2 = v % 3 == 0 ? 0.25f : 0.0f;
    p.joints.insert(p.joints.end(), {v % 3, (v + 1) % 3, (v + 2) % 3, 0});
    p.weights.insert(p.weights.end(), {w0, w1, w2, 0.0f});
  }
  for (int t = 0; t + 2 < 30; t += 3) p.triangles.emplace_back(t, t + 1, t + 2);
  a.meshes.push_back(Mesh{"body", {p}, {}, {}});
  Skin s;
  s.joints = {1, 2, 3};
  const auto world = forward_kinematics(a, topological_order(a), rest_state(a), {});
  for (int j : s.joints) s.inverse_bind.push_back(world[j].inverse());
  a.skins.push_back(s);
  return a;
}

std::vector<Vec3> skin(const RiggedAsset& a, const RigState& s, const Pose& pose = {}) {
  return skin_asset(a, prepare_skinning(a), topological_order(a), s, pose);
}

TEST(Lbs, RestPoseReproducesBindPositions) {
  const RiggedAsset a = chain_asset();
  const auto v = skin(a, rest_state(a));
  const auto& bind = a.meshes[0].primitives[0].positions;
  ASSERT_EQ(v.size(), bind.size());
  for (std::size_t i = 0; i < v.size(); ++i)
    EXPECT_LT((v[i] - bind[i]).norm(), 1e-12) << i;  // carrier's +50 x ignored
}

TEST(Lbs, MatchesPerVertexFormula) {
  const RiggedAsset a = chain_asset();
  RigState s = rest_state(a);
  s.locals[2].rotation = axis_angle(1.1, Vec3(0.2, 1, 0.3));
  s.locals[3].translation = Vec3(0.3, 1.2, -0.1);
  Pose pose;
  pose.rotations.assign(a.nodes.size(), Vec3::Zero());
  pose.rotations[1] = Vec3(0.1, -0.4, 0.2);
  const auto v = skin(a, s, pose);
  const auto world = forward_kinematics(a, topological_order(a), s, pose.rotations);
  const Primitive& p = a.meshes[0].primitives[0];
  for (std::size_t i = 0; i < p.positions.size(); ++i) {
    Vec3 want = Vec3::Zero();
    double sum = 0;
    for (int k = 0; k < 4; ++k) sum += p.weights[4 * i + k];
    for (int k = 0; k < 4; ++k) {
      const int j = p.joints[4 * i + k];
      const Mat4 M = world[a.skins[0].joints[j]] * a.skins[0].inverse_bind[j];
      want += p.weights[4 * i + k] / sum *
              (M.topLeftCorner<3, 3>() * p.positions[i] + M.topRightCorner<3, 1>());
    }
    EXPECT_LT((v[i] - want).norm(), 1e-12) << i;
  }
}

TEST(Lbs, ArticulationRotatesInLocalFrameAfterRestRotation) {
  const RiggedAsset a = chain_asset();
  const Vec3 art(0.0, 0.7, 0.2);
  Pose pose;
  pose.rotations.assign(a.nodes.size(), Vec3::Zero());
  pose.rotations[2] = art;
  const RigState s = rest_state(a);
  const auto world = forward_kinematics(a, topological_order(a), s, pose.rotations);
  const auto rest = forward_kinematics(a, topological_order(a), s, {});
  const Node& mid = a.nodes[2];
  // local(mid) = T * R * exp([a]) * S.
  Mat4 local = Mat4::Identity();
  local.topLeftCorner<3, 3>() =
      mid.rotation.toRotationMatrix() * rotation_from_axis_angle(art) * mid.scale.asDiagonal();
  local.topRightCorner<3, 1>() = mid.translation;
  EXPECT_TRUE(world[2].isApprox(rest[1] * local, 1e-12));
  EXPECT_TRUE(world[3].isApprox(rest[1] * local * a.nodes[3].local_matrix(), 1e-12));
  // The other order (articulation before the rest rotation) is a different pose.
  Mat4 wrong = local;
  wrong.topLeftCorner<3, 3>() =
      rotation_from_axis_angle(art) * mid.rotation.toRotationMatrix() * mid.scale.asDiagonal();
  EXPECT_GT((world[3] - rest[1] * wrong * a.nodes[3].local_matrix()).norm(), 1e-3);
  // a = 0 is exactly the rest pose.
  EXPECT_TRUE(local_matrix(s.locals[2], Vec3::Zero()).isApprox(mid.local_matrix(), 0.0));
}

TEST(Lbs, GlobalSimilarityAppliesAfterSkinning) {
  const RiggedAsset a = chain_asset();
  const RigState s = rest_state(a);
  Pose pose;
  pose.global = Similarity::from_yaw(2.0, 90.0, Vec3(1, 2, 3));
  const auto plain = skin(a, s);
  const auto placed = skin(a, s, pose);
  const Mat3 Ry = Eigen::AngleAxisd(std::numbers::pi / 2, Vec3::UnitY()).toRotationMatrix();
  for (std::size_t i = 0; i < plain.size(); ++i)
    EXPECT_LT((placed[i] - (Vec3(1, 2, 3) + 2.0 * Ry * plain[i])).norm(), 1e-12);
  // R_y(90) maps +x to -z: x = (1, 0, 0) lands at (1, 2, 1).
  EXPECT_TRUE(pose.global.apply(Vec3(1, 0, 0)).isApprox(Vec3(1, 2, 1), 1e-12));
  // The whole-array form gives the same bits as one point at a time.
  const std::vector<Vec3> all = pose.global.apply(plain);
  ASSERT_EQ(all.size(), plain.size());
  for (std::size_t i = 0; i < plain.size(); ++i) EXPECT_EQ(all[i], pose.global.apply(plain[i]));
}

TEST(Lbs, RigidMeshRidesItsNode) {
  RiggedAsset a;
  a.nodes.resize(2);
  a.nodes[0].translation = Vec3(0, 3, 0);
  a.nodes[0].rotation = axis_angle(std::numbers::pi / 2, Vec3::UnitZ());
  a.nodes[0].children = {1};
  a.nodes[1].parent = 0;
  a.nodes[1].mesh = 0;
  a.nodes[1].translation = Vec3(1, 0, 0);
  a.nodes[1].scale = Vec3(2, 2, 2);
  Primitive p;
  p.positions = {Vec3(0, 0, 0), Vec3(1, 0, 0), Vec3(0, 0, 1)};
  p.triangles = {Vec3i(0, 1, 2)};
  a.meshes.push_back(Mesh{"box", {p}, {}, {}});
  const auto v = skin(a, rest_state(a));
  // Node 1 world: translate (0,3,0), rotate 90 about z, translate (1,0,0), scale 2.
  EXPECT_TRUE(v[0].isApprox(Vec3(0, 4, 0), 1e-12));
  EXPECT_TRUE(v[1].isApprox(Vec3(0, 6, 0), 1e-12));
  EXPECT_TRUE(v[2].isApprox(Vec3(0, 4, 2), 1e-12));
  // Articulating the parent carries it along.
  Pose pose;
  pose.rotations = {Vec3(0, 0, -std::numbers::pi / 2), Vec3::Zero()};
  const auto w = skin_asset(a, prepare_skinning(a), topological_order(a), rest_state(a), pose);
  EXPECT_TRUE(w[1].isApprox(Vec3(3, 3, 0), 1e-12));
}

TEST(Lbs, MorphTargetsApplyBeforeSkinning) {
  RiggedAsset a = chain_asset();
  Primitive& p = a.meshes[0].primitives[0];
  p.targets.resize(1);
  p.targets[0].positions.assign(p.positions.size(), Vec3(0, 0, 0.5));
  a.meshes[0].default_weights = {0.5};
  RigState s = rest_state(a);
  s.locals[1].rotation = axis_angle(0.9, Vec3::UnitX());
  const auto v = skin(a, s);
  // Same as skinning the displaced bind mesh without morphs.
  RiggedAsset b = a;
  for (Vec3& x : b.meshes[0].primitives[0].positions) x += Vec3(0, 0, 0.25);
  b.meshes[0].primitives[0].targets.clear();
  const auto w = skin(b, s);
  for (std::size_t i = 0; i < v.size(); ++i) EXPECT_LT((v[i] - w[i]).norm(), 1e-12);
  // A state's weights override the defaults: weight 0 skins the undisplaced mesh.
  RiggedAsset plain = a;
  plain.meshes[0].primitives[0].targets.clear();
  s.morph_weights[0] = {0.0};
  const auto r = skin(a, s);
  const auto r_plain = skin(plain, s);
  for (std::size_t i = 0; i < v.size(); ++i) EXPECT_LT((r[i] - r_plain[i]).norm(), 1e-12);
  // Node weights override the mesh defaults too: the rest pose is then the bind mesh.
  a.nodes[0].weights = {0.0};
  const auto q = skin(a, rest_state(a));
  for (std::size_t i = 0; i < q.size(); ++i) EXPECT_LT((q[i] - p.positions[i]).norm(), 1e-12);
}

TEST(Lbs, WeightlessVertexStaysAndBadJointThrows) {
  RiggedAsset a = chain_asset();
  Primitive& p = a.meshes[0].primitives[0];
  std::fill(p.weights.begin(), p.weights.begin() + 4, 0.0f);
  RigState s = rest_state(a);
  s.locals[1].translation += Vec3(5, 0, 0);
  const auto v = skin(a, s);
  EXPECT_EQ(v[0], p.positions[0]);
  EXPECT_GT((v[1] - p.positions[1]).norm(), 1.0);
  p.joints[5] = 3;  // skin has joints 0..2
  EXPECT_THROW(prepare_skinning(a), InvalidInput);
}

TEST(Lbs, SkinningDataLayout) {
  const RiggedAsset a = chain_asset();
  const SkinningData d = prepare_skinning(a);
  EXPECT_EQ(d.vertex_count(), 30u);
  EXPECT_EQ(d.influences, 4);
  EXPECT_EQ(d.slot.size(), 30u * 4);
  EXPECT_EQ(d.triangles.size(), 10u);
  for (std::size_t v = 0; v < 30; ++v) {
    double sum = 0;
    for (int k = 0; k < 4; ++k) sum += d.weight[v * 4 + k];
    EXPECT_NEAR(sum, 1.0, 1e-12);
  }
}

}  // namespace
}  // namespace a3syn
