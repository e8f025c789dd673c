// The pipeline on the rig's own degrees of freedom (issue 9, rig/degrees_of_freedom.h): on a
// shared Quaternius rig whose clips move the feet by translation, an oracle run reaches a
// lower joint error with bone translations than with rotations only, and the solved pose
// (node TRS, as posed.glb writes it) is the fit's own; on the procedural quadruped, whose
// clips translate no bone, the translations change nothing at all.
#include <gtest/gtest.h>

#include "a3syn/asset/load.h"
#include "a3syn/asset/node_order.h"
#include "a3syn/bench/pose_error.h"
#include "a3syn/core/bounding_box.h"
#include "a3syn/examples/example_quadruped.h"
#include "a3syn/examples/example_scene.h"
#include "a3syn/optim/articulation.h"
#include "a3syn/pipeline/cases.h"
#include "a3syn/pipeline/clip_source.h"
#include "a3syn/pipeline/oracle_source.h"
#include "a3syn/pipeline/pipeline.h"
#include "a3syn/pipeline/placement.h"
#include "a3syn/rig/clip_sampling.h"
#include "a3syn/rig/forward_kinematics.h"
#include "a3syn/rig/freeze_pose.h"
#include "a3syn/rig/posed_mesh.h"
#include "a3syn/scene/scene_mesh.h"
#include "small_options.h"
#include "support/shared_data.h"

using namespace a3syn;
using a3syn::test::small_pipeline_options;

namespace {

std::vector<Vec3> joints(const std::vector<Mat4>& world, const Similarity& g,
                         const std::vector<int>& nodes) {
  std::vector<Vec3> out;
  for (int n : nodes) out.push_back(g.apply(world[n].topRightCorner<3, 1>()));
  return out;
}

}  // namespace

TEST(PipelineDof, ShibaGallopOracleIsCloserWithTranslations) {
  A3SYN_REQUIRE_SHARED("benchmark/cases.json", "assets/rigs/ShibaInu.glb",
                       "assets/scenes/bridge.glb");
  const std::filesystem::path root = test::shared_dir();
  const std::filesystem::path cases = root / "benchmark" / "cases.json";
  const CaseInputs c = read_case(cases, root, "shiba_bridge_run");
  const CaseTarget target = read_case_target(cases, "shiba_bridge_run");
  ASSERT_EQ(target.clip, "Gallop");
  const RiggedAsset asset = load_asset(c.object);
  const TriangleMesh scene = load_scene_mesh(c.scene);
  const PipelineOptions base = small_pipeline_options();
  const PreparedScene job = prepare_scene(asset, scene, c.initial, base);

  const Articulation model(asset, rest_state(asset));
  std::vector<int> counted;  // nodes of the bones that carry skin weight (bench/pose_error.h)
  for (int b : weighted_bones(model)) counted.push_back(model.bone_node()[b]);
  std::vector<int> all(counted.size());
  for (std::size_t i = 0; i < all.size(); ++i) all[i] = static_cast<int>(i);
  const std::vector<int> order = topological_order(asset);
  const std::vector<Vec3> truth =
      joints(forward_kinematics(asset, order, sample_clip(asset, target.clip, target.time), {}),
             target.placement, counted);
  const double body = bounding_box(job.rest.vertices).longest_side();
  const auto joint_error = [&](const Pose& pose) {
    const std::vector<Vec3> got = joints(
        forward_kinematics(asset, order, rest_state(asset), pose.rotations, pose.translations),
        pose.global, counted);
    return mean_joint_error(got, truth, all) / body;
  };

  IdsCorrespondence ids;
  const auto solve = [&](bool translate) {
    PipelineOptions o = base;
    o.dof.translate = translate;
    OracleProposalSource oracle(asset, scene, target, 1);
    return run_pipeline(job, c.prompt, {&oracle, &ids, nullptr, nullptr, {}, {}}, o);
  };
  const PipelineResult with = solve(true);
  const PipelineResult without = solve(false);

  // The feet (IK controllers) and the body get translations; rotations only get none.
  EXPECT_GE(with.translated_nodes.size(), 4u);
  EXPECT_EQ(with.parameters.D.size(), with.translated_nodes.size());
  ASSERT_EQ(with.pose.translations.size(), asset.nodes.size());
  EXPECT_TRUE(without.translated_nodes.empty());
  EXPECT_TRUE(without.pose.translations.empty());
  double moved = 0;
  for (int n : with.translated_nodes) moved = std::max(moved, with.pose.translations[n].norm());
  EXPECT_GT(moved, 0.0);

  const double e_with = joint_error(with.pose), e_without = joint_error(without.pose);
  std::printf(
      "shiba_bridge_run oracle, 128 px: joint error %.2f%% with translations, %.2f%% "
      "rotations only; largest seam gap %.3f%%\n",
      100 * e_with, 100 * e_without, 100 * with.terms.seam_gap);
  EXPECT_LT(e_with, e_without);
  EXPECT_LE(with.terms.seam_gap, 0.01);  // issue 9: <= 1% of the body length

  // posed.glb's node TRS (freeze_pose) is the pose the fit solved: the chain's vertices.
  const RiggedAsset frozen = freeze_pose(asset, rest_state(asset), with.pose);
  Pose placed;
  placed.global = with.pose.global;
  const TriangleMesh a = posed_mesh(frozen, rest_state(frozen), placed);
  const TriangleMesh b = posed_mesh(asset, rest_state(asset), with.pose);
  ASSERT_EQ(a.vertices.size(), b.vertices.size());
  double gap = 0;
  for (std::size_t v = 0; v < a.vertices.size(); ++v)
    gap = std::max(gap, (a.vertices[v] - b.vertices[v]).norm());
  EXPECT_LT(gap, 1e-9 * body);
}

TEST(PipelineDof, QuadrupedWithoutTranslatedBonesIsBitIdentical) {
  const RiggedAsset rig = make_example_quadruped();
  const TriangleMesh scene = make_example_scene("meadow");
  PipelineOptions o = small_pipeline_options();
  o.stage2.rounds = 1;
  PlacementOptions p;
  p.yaw_deg = 30;
  const PreparedScene job =
      prepare_scene(rig, scene, place_object(posed_mesh(rig, rest_state(rig)).vertices, p), o);
  const std::string prompt = "a dog lowering its head to graze";
  IdsCorrespondence ids;
  const auto solve = [&](bool translate) {
    PipelineOptions q = o;
    q.dof.translate = translate;
    ClipProposalSource clip(rig, scene, job.sdf, job.placement, prompt);
    return run_pipeline(job, prompt, {&clip, &ids, nullptr, nullptr, {}, {}}, q);
  };
  const PipelineResult with = solve(true), without = solve(false);
  EXPECT_TRUE(with.translated_nodes.empty());
  EXPECT_TRUE(with.pose.translations.empty());
  EXPECT_TRUE(with.parameters.D.empty());
  ASSERT_EQ(with.parameters.A.size(), without.parameters.A.size());
  for (std::size_t b = 0; b < with.parameters.A.size(); ++b)
    EXPECT_EQ(with.parameters.A[b], without.parameters.A[b]) << "bone " << b;
  EXPECT_EQ(with.parameters.T.translation, without.parameters.T.translation);
  EXPECT_EQ(with.parameters.T.rotation, without.parameters.T.rotation);
  EXPECT_EQ(with.parameters.T.log_scale, without.parameters.T.log_scale);
  EXPECT_EQ(with.terms.total, without.terms.total);
  EXPECT_EQ(with.metrics.non_collision, without.metrics.non_collision);
}
