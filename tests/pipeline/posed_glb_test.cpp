// write_posed_glb: the solved pose is the file's rest TRS and its first (one-key) action, the
// placement sits on an armature node that owns the skeleton, the scene is a separate root,
// and the Khronos validator accepts the file.
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <nlohmann/json.hpp>

#include "a3syn/asset/load.h"
#include "a3syn/examples/example_quadruped.h"
#include "a3syn/examples/example_scene.h"
#include "a3syn/pipeline/posed_glb.h"
#include "a3syn/rig/clip_sampling.h"
#include "a3syn/rig/forward_kinematics.h"
#include "a3syn/rig/lbs.h"
#include "asset/writer_fixtures.h"

using namespace a3syn;
namespace fs = std::filesystem;

namespace {

fs::path out_dir() {
  const fs::path d = fs::temp_directory_path() / ("a3syn_posed_glb_" + std::to_string(::getpid()));
  fs::create_directories(d);
  return d;
}

Pose some_pose(const RiggedAsset& a) {
  Pose p;
  p.rotations.assign(a.nodes.size(), Vec3::Zero());
  for (std::size_t i = 0; i < a.nodes.size(); ++i)
    p.rotations[i] = Vec3(0.1 * std::sin(i), 0.05 * (i % 3), -0.07 * std::cos(i));
  p.global = Similarity::from_yaw(1.7, 40, Vec3(0.5, 0.2, -1));
  return p;
}

std::vector<Vec3> skin(const RiggedAsset& a, const RigState& s, const Pose& p) {
  return skin_asset(a, prepare_skinning(a), topological_order(a), s, p);
}

double max_error(const std::vector<Vec3>& a, const std::vector<Vec3>& b) {
  if (a.size() != b.size()) return 1e300;
  double e = 0;
  for (std::size_t i = 0; i < a.size(); ++i) e = std::max(e, (a[i] - b[i]).norm());
  return e;
}

}  // namespace

TEST(PosedGlb, ReloadsOnTheSolvedPoseWithAOneKeyActionFirst) {
  const RiggedAsset rig = make_example_quadruped();
  const RigState state = sample_clip(rig, "walk", 0.3);
  const Pose pose = some_pose(rig);
  const fs::path file = out_dir() / "posed.glb";
  write_posed_glb(rig, state, pose, file);
  const RiggedAsset back = load_asset(file);
  const std::vector<Vec3> want = skin(rig, state, pose);
  EXPECT_LT(max_error(skin(back, rest_state(back), Pose{}), want), 1e-5);
  ASSERT_EQ(back.clips.size(), 1u);
  EXPECT_EQ(back.clips[0].name, "a3syn_pose");
  EXPECT_LT(max_error(skin(back, sample_clip(back, back.clips[0], 0.0), Pose{}), want), 1e-5);
  // The armature node is the single root above the rig and the skin's skeleton.
  ASSERT_EQ(back.roots.size(), 1u);
  EXPECT_EQ(back.nodes[back.roots[0]].name, "Armature");
  EXPECT_EQ(back.skins.at(0).skeleton, back.roots[0]);
  PosedGlbOptions keep;
  keep.keep_clips = true;
  write_posed_glb(rig, state, pose, file, keep);
  const RiggedAsset kept = load_asset(file);
  ASSERT_EQ(kept.clips.size(), rig.clips.size() + 1);
  EXPECT_EQ(kept.clips[0].name, "a3syn_pose");
  EXPECT_EQ(kept.clips[1].name, rig.clips[0].name);
}

TEST(PosedGlb, SceneIsBesideTheRigNotUnderIt) {
  const RiggedAsset rig = make_example_quadruped();
  const TriangleMesh scene = make_example_scene("stairs");
  PosedGlbOptions o;
  o.scene = &scene;
  const fs::path file = out_dir() / "with_scene.glb";
  write_posed_glb(rig, rest_state(rig), some_pose(rig), file, o);
  const RiggedAsset back = load_asset(file);
  ASSERT_EQ(back.roots.size(), 2u);
  int scene_node = -1, armature = -1;
  for (int r : back.roots) {
    if (back.nodes[r].name == "scene") scene_node = r;
    if (back.nodes[r].name == "Armature") armature = r;
  }
  ASSERT_GE(scene_node, 0);
  ASSERT_GE(armature, 0);
  EXPECT_EQ(back.nodes[scene_node].parent, -1);
  EXPECT_GE(back.nodes[scene_node].mesh, 0);
  EXPECT_EQ(back.skins.at(0).skeleton, armature);
}

// Blender's importer rebuilds a bone's bind pose from the inverse bind matrices only where the
// bone's parent is a joint or the skin's skeleton; elsewhere it takes the node's (posed) TRS.
// A rig whose skeleton roots hang under a non-joint node (ShibaInu's Body and IK controllers
// under AnimalArmature) must name that node, not the armature root above it.
TEST(PosedGlb, SkeletonIsTheNodeAboveEverySkeletonRoot) {
  RiggedAsset rig = test::two_bone_fixture();  // root (no joint) -> bone0 -> bone1
  const int root = rig.roots.at(0), ik = static_cast<int>(rig.nodes.size());
  Node controller;
  controller.name = "ik";
  controller.parent = root;
  controller.translation = Vec3(0.3, 0.2, 0.1);
  rig.nodes.push_back(controller);
  rig.nodes[root].children.push_back(ik);
  rig.skins[0].joints.push_back(ik);
  rig.skins[0].inverse_bind.push_back(controller.local_matrix().inverse());
  const fs::path file = out_dir() / "two_roots.glb";
  write_posed_glb(rig, rest_state(rig), some_pose(rig), file);
  const RiggedAsset back = load_asset(file);
  ASSERT_EQ(back.nodes[back.roots.at(0)].name, "Armature");
  const Skin& s = back.skins.at(0);
  ASSERT_GE(s.skeleton, 0);
  EXPECT_EQ(back.nodes[s.skeleton].name, "root");
  for (int j : s.joints) {
    const int parent = back.nodes[j].parent;
    EXPECT_TRUE(parent == s.skeleton ||
                std::find(s.joints.begin(), s.joints.end(), parent) != s.joints.end())
        << back.nodes[j].name << "'s parent is neither a joint nor the skeleton";
  }
}

TEST(PosedGlb, PassesTheKhronosValidator) {
  const RiggedAsset rig = make_example_quadruped();
  const TriangleMesh scene = make_example_scene("meadow");
  PosedGlbOptions o;
  o.scene = &scene;
  const fs::path file = out_dir() / "validate.glb";
  write_posed_glb(rig, sample_clip(rig, "sit", 0.5), some_pose(rig), file, o);
  const test::ValidatorResult r = test::run_gltf_validator(file);
  if (!r.available) GTEST_SKIP() << r.reason;
  EXPECT_EQ(r.exit_code, 0) << r.output;
  const auto summary = nlohmann::json::parse(r.output, nullptr, false);
  ASSERT_FALSE(summary.is_discarded()) << r.output;
  EXPECT_EQ(summary["errors"], 0) << r.output;
}
