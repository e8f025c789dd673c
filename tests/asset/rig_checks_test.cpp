// Rig checks: a clean rig passes everything; each injected defect is caught with the right
// status and its numbers in the message.
#include <gtest/gtest.h>

#include <cmath>
#include <iostream>
#include <limits>
#include <nlohmann/json.hpp>

#include "a3syn/asset/gltf_reader.h"
#include "a3syn/examples/example_quadruped.h"
#include "a3syn/rig/rig_checks.h"
#include "support/shared_data.h"

namespace a3syn {
namespace {

const CheckResult& find(const std::vector<CheckResult>& rs, const std::string& name) {
  for (const auto& r : rs)
    if (r.name == name) return r;
  static CheckResult missing{"missing", CheckStatus::Fail, "no such check"};
  ADD_FAILURE() << "no check named " << name;
  return missing;
}

bool contains(const std::string& s, const std::string& part) {
  return s.find(part) != std::string::npos;
}

std::string dump(const std::vector<CheckResult>& rs) {
  std::string s;
  for (const auto& r : rs)
    s += std::string(to_string(r.status)) + " " + r.name + ": " + r.message + "\n";
  return s;
}

Primitive& prim(RiggedAsset& a) { return a.meshes[0].primitives[0]; }

TEST(RigChecks, CleanRigPassesEverything) {
  const auto rs = check_rig(make_two_bone_cylinder());
  for (const char* name : {"hierarchy", "skin-references", "weights-finite", "weights-non-negative",
                           "joint-indices", "weights-normalised", "vertices-influenced",
                           "joints-used", "inverse-binds", "uniform-scale", "bind-matches-rest"})
    EXPECT_EQ(find(rs, name).status, CheckStatus::Pass) << dump(rs);
  EXPECT_FALSE(any_failed(rs));
  const nlohmann::json j = to_json(rs);
  EXPECT_EQ(j["status"], "PASS");
  ASSERT_EQ(j["checks"].size(), rs.size());
  EXPECT_EQ(j["checks"][0]["name"], rs[0].name);
  EXPECT_EQ(j["checks"][0]["status"], "PASS");
  EXPECT_EQ(j["checks"][0]["message"], rs[0].message);
}

TEST(RigChecks, NanWeightFails) {
  RiggedAsset a = make_two_bone_cylinder();
  prim(a).weights[4 * 7 + 1] = std::numeric_limits<float>::quiet_NaN();
  const auto rs = check_rig(a);
  const auto& r = find(rs, "weights-finite");
  EXPECT_EQ(r.status, CheckStatus::Fail);
  EXPECT_TRUE(contains(r.message, "1 weights")) << r.message;
  EXPECT_TRUE(contains(r.message, "vertex 7")) << r.message;
  EXPECT_TRUE(any_failed(rs));
  EXPECT_EQ(to_json(rs)["status"], "FAIL");
}

TEST(RigChecks, JointIndexOutOfRangeFails) {
  RiggedAsset a = make_two_bone_cylinder();
  prim(a).joints[4 * 3 + 0] = 5;  // weight of slot 0 is positive there
  const auto rs = check_rig(a);
  const auto& r = find(rs, "joint-indices");
  EXPECT_EQ(r.status, CheckStatus::Fail) << dump(rs);
  EXPECT_TRUE(contains(r.message, "vertex 3 names joint 5 of 2")) << r.message;
  // Skinning cannot run, so the bind comparison says it was not done rather than crashing.
  EXPECT_EQ(find(rs, "bind-matches-rest").status, CheckStatus::Warn);
  // Out-of-range padding with zero weight is only a warning.
  RiggedAsset b = make_two_bone_cylinder();
  prim(b).joints[4 * 3 + 3] = 9;
  EXPECT_EQ(find(check_rig(b), "joint-indices").status, CheckStatus::Warn);
}

TEST(RigChecks, CycleFails) {
  RiggedAsset a = make_two_bone_cylinder();
  a.nodes[0].parent = 1;
  a.nodes[1].children = {0};
  const auto rs = check_rig(a);
  const auto& r = find(rs, "hierarchy");
  EXPECT_EQ(r.status, CheckStatus::Fail);
  EXPECT_TRUE(contains(r.message, "cycle")) << r.message;
  EXPECT_TRUE(any_failed(rs));
  // A cycle only in the children lists is caught too.
  RiggedAsset b = make_two_bone_cylinder();
  b.nodes[1].children = {0};
  EXPECT_EQ(find(check_rig(b), "hierarchy").status, CheckStatus::Fail);
}

TEST(RigChecks, InconsistentChildrenWarn) {
  RiggedAsset a = make_two_bone_cylinder();
  a.nodes[0].children.clear();
  const auto rs = check_rig(a);
  const auto& r = find(rs, "hierarchy");
  EXPECT_EQ(r.status, CheckStatus::Warn);
  EXPECT_TRUE(contains(r.message, "bone1")) << r.message;
}

TEST(RigChecks, UnnormalisedRowWarnsWithTheWorstRow) {
  RiggedAsset a = make_two_bone_cylinder();
  for (int k = 0; k < 4; ++k)
    prim(a).weights[4 * 40 + k] *= 0.9f;  // a mid-cylinder row sums to 0.9
  for (int k = 0; k < 4; ++k) prim(a).weights[4 * 41 + k] *= 0.95f;
  const auto rs = check_rig(a);
  const auto& r = find(rs, "weights-normalised");
  EXPECT_EQ(r.status, CheckStatus::Warn);
  EXPECT_TRUE(contains(r.message, "worst row sums to 0.9 ")) << r.message;
  EXPECT_TRUE(contains(r.message, "vertex 40")) << r.message;
  EXPECT_TRUE(contains(r.message, "2 of 110 rows")) << r.message;
  EXPECT_FALSE(any_failed(rs));
  // Skinning renormalises, so the rest pose still reproduces the bind mesh.
  EXPECT_EQ(find(rs, "bind-matches-rest").status, CheckStatus::Pass);
}

TEST(RigChecks, NonUniformScaleInAChainWarns) {
  RiggedAsset a = make_two_bone_cylinder();
  a.nodes[1].scale = Vec3(1, 2, 1);
  const auto rs = check_rig(a);
  const auto& r = find(rs, "uniform-scale");
  EXPECT_EQ(r.status, CheckStatus::Warn);
  EXPECT_TRUE(contains(r.message, "bone1 (1 2 1)")) << r.message;
  EXPECT_FALSE(any_failed(rs));
  // Uniform scale in the chain is fine.
  RiggedAsset b = make_two_bone_cylinder();
  b.nodes[0].scale = Vec3::Constant(0.01);
  EXPECT_EQ(find(check_rig(b), "uniform-scale").status, CheckStatus::Pass);
}

TEST(RigChecks, WrongInverseBindReportsItsError) {
  const double L = 2.0, r = 0.2;
  RiggedAsset a = make_two_bone_cylinder(L, r);
  a.skins[0].inverse_bind[1](0, 3) += 0.1;  // joint 1's bind moved 0.1 m along x
  const auto rs = check_rig(a);
  const auto& c = find(rs, "bind-matches-rest");
  EXPECT_EQ(c.status, CheckStatus::Warn);
  // Vertices weighted fully to bone1 move by exactly 0.1 m; the bind mesh's diagonal is
  // sqrt(L^2 + 8 r^2) (a 12-gon spans 2r in x and z).
  char expected[64];
  std::snprintf(expected, sizeof expected, "max error %.3g of the bbox diagonal %.3g",
                0.1 / std::sqrt(L * L + 8 * r * r), std::sqrt(L * L + 8 * r * r));
  EXPECT_TRUE(contains(c.message, expected)) << c.message << " (expected " << expected << ")";
  EXPECT_TRUE(contains(c.message, "1 of 2 influencing joints")) << c.message;
  EXPECT_FALSE(any_failed(rs));
}

TEST(RigChecks, SkinSpaceBindWithAMovedMeshNodeStillPasses) {
  // glTF ignores the skinned mesh node's transform: a rig whose bind lives in skin space is fine.
  RiggedAsset a = make_two_bone_cylinder();
  a.nodes[2].translation = Vec3(3, 0, 0);
  const auto rs = check_rig(a);
  const auto& c = find(rs, "bind-matches-rest");
  EXPECT_EQ(c.status, CheckStatus::Pass);
  EXPECT_TRUE(contains(c.message, "skin space")) << c.message;
}

TEST(RigChecks, SingularInverseBindFails) {
  RiggedAsset a = make_two_bone_cylinder();
  a.skins[0].inverse_bind[0].topLeftCorner<3, 3>().setZero();
  const auto rs = check_rig(a);
  EXPECT_EQ(find(rs, "inverse-binds").status, CheckStatus::Fail);
  EXPECT_TRUE(any_failed(rs));
}

TEST(RigChecks, VerticesWithoutInfluenceWarnWithTheirCount) {
  RiggedAsset a = make_two_bone_cylinder();
  for (int v : {2, 30, 31})
    for (int k = 0; k < 4; ++k) prim(a).weights[4 * v + k] = 0;
  const auto rs = check_rig(a);
  const auto& r = find(rs, "vertices-influenced");
  EXPECT_EQ(r.status, CheckStatus::Warn);
  EXPECT_TRUE(contains(r.message, "3 skinned vertices")) << r.message;
  EXPECT_TRUE(contains(r.message, "vertex 2")) << r.message;
  EXPECT_FALSE(any_failed(rs));
}

TEST(RigChecks, NegativeWeightWarns) {
  RiggedAsset a = make_two_bone_cylinder();
  prim(a).weights[4 * 5 + 2] = -0.25f;
  const auto rs = check_rig(a);
  const auto& r = find(rs, "weights-non-negative");
  EXPECT_EQ(r.status, CheckStatus::Warn);
  EXPECT_TRUE(contains(r.message, "-0.25")) << r.message;
}

TEST(RigChecks, IdleHelperJointIsANote) {
  RiggedAsset a = make_two_bone_cylinder();
  Node helper;
  helper.name = "ik_target";
  helper.parent = 1;
  a.nodes[1].children.push_back(static_cast<int>(a.nodes.size()));
  a.nodes.push_back(helper);
  a.skins[0].joints.push_back(static_cast<int>(a.nodes.size()) - 1);
  a.skins[0].inverse_bind.push_back(Mat4::Identity());
  const auto rs = check_rig(a);
  const auto& r = find(rs, "joints-used");
  EXPECT_EQ(r.status, CheckStatus::Pass);
  EXPECT_TRUE(contains(r.message, "1 of 3 joints influence no vertex")) << r.message;
  EXPECT_TRUE(contains(r.message, "ik_target")) << r.message;
}

TEST(RigChecks, BadReferencesFail) {
  RiggedAsset a = make_two_bone_cylinder();
  a.skins[0].joints[1] = 42;
  EXPECT_EQ(find(check_rig(a), "skin-references").status, CheckStatus::Fail);
  RiggedAsset b = make_two_bone_cylinder();
  b.skins[0].inverse_bind.pop_back();
  EXPECT_TRUE(any_failed(check_rig(b)));
}

TEST(RigChecks, QuadrupedWithInjectedDefects) {
  // The same defects on the bigger rig, at once: each is reported, none hides another.
  RiggedAsset a = make_example_quadruped();
  Primitive& p = a.meshes[0].primitives[1];
  for (int k = 0; k < 4; ++k) p.weights[4 * 10 + k] *= 0.9f;
  a.nodes[3].scale = Vec3(1, 1, 1.5);
  const auto rs = check_rig(a);
  EXPECT_EQ(find(rs, "weights-normalised").status, CheckStatus::Warn);
  EXPECT_TRUE(contains(find(rs, "weights-normalised").message, "primitive 1 vertex 10"))
      << dump(rs);
  EXPECT_TRUE(contains(find(rs, "uniform-scale").message, "spine3")) << dump(rs);
  EXPECT_EQ(find(rs, "bind-matches-rest").status, CheckStatus::Warn) << dump(rs);
  EXPECT_FALSE(any_failed(rs));
}

TEST(RigChecks, SharedRigsHaveNoFailure) {
  A3SYN_REQUIRE_SHARED();
  const auto dir = test::shared_dir() / "assets" / "rigs";
  int rigs = 0;
  for (const auto& entry : std::filesystem::directory_iterator(dir)) {
    if (entry.path().extension() != ".glb" && entry.path().extension() != ".gltf") continue;
    ++rigs;
    const RiggedAsset a = read_gltf(entry.path());
    const auto rs = check_rig(a);
    std::cout << entry.path().filename().string() << " -> "
              << to_json(rs)["status"].get<std::string>() << "\n";
    for (const auto& r : rs)
      std::cout << "  " << to_string(r.status) << " " << r.name << ": " << r.message << "\n";
    EXPECT_FALSE(any_failed(rs)) << entry.path() << "\n" << dump(rs);
  }
  EXPECT_EQ(rigs, 13);
}

TEST(RigChecks, FileWithoutSkinnedMeshFails) {
  RiggedAsset a = make_two_bone_cylinder();
  for (Node& n : a.nodes) n.skin = -1;
  const auto rs = check_rig(a);
  EXPECT_EQ(find(rs, "skinned-mesh").status, CheckStatus::Fail);
  EXPECT_NE(find(rs, "skinned-mesh").message.find("nothing to pose"), std::string::npos);
  EXPECT_EQ(find(check_rig(make_two_bone_cylinder()), "skinned-mesh").status, CheckStatus::Pass);
}

}  // namespace
}  // namespace a3syn
