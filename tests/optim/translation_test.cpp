// Bone translations (issue 9): detection from the rig, the chain's translation adjoint, the
// translation penalty and the seam term against central differences, and a rig without
// translations behaving exactly as with rotations only.
#include <gtest/gtest.h>

#include "a3syn/bench/synthetic_targets.h"
#include "a3syn/core/errors.h"
#include "a3syn/examples/example_quadruped.h"
#include "a3syn/optim/fit.h"
#include "a3syn/optim/fit_pose.h"
#include "a3syn/optim/objective.h"
#include "a3syn/rig/degrees_of_freedom.h"
#include "a3syn/rig/freeze_pose.h"
#include "test_rig.h"

namespace a3syn {
namespace {

using test::central_differences;
using test::relative_error;

int node_named(const RiggedAsset& a, const std::string& name) {
  for (std::size_t i = 0; i < a.nodes.size(); ++i)
    if (a.nodes[i].name == name) return static_cast<int>(i);
  return -1;
}

// The test creature with its front foot hung under a separate root "ik_ctrl" (a skin joint
// without weight), as IK controllers are exported: the foot keeps its rest world matrix and
// still shares vertices with the leg, which is now no ancestor of it. A clip translates the
// neck.
RiggedAsset detached_foot_creature() {
  RiggedAsset a = test::make_test_creature();
  const auto world = forward_kinematics(a, topological_order(a), rest_state(a), {});
  const int foot = node_named(a, "front_foot"), leg = node_named(a, "front_leg");
  Node ik;
  ik.name = "ik_ctrl";
  ik.translation = world[foot].topRightCorner<3, 1>() + Vec3(0.0, -0.05, 0.0);
  a.nodes.push_back(ik);
  const int ik_node = static_cast<int>(a.nodes.size()) - 1;
  a.roots.push_back(ik_node);
  auto& kids = a.nodes[leg].children;
  kids.erase(std::find(kids.begin(), kids.end(), foot));
  a.nodes[foot].parent = ik_node;
  a.nodes[ik_node].children.push_back(foot);
  a.nodes[foot].matrix = a.nodes[ik_node].local_matrix().inverse() * world[foot];
  a.nodes[foot].has_matrix = true;
  a.skins[0].joints.push_back(ik_node);
  a.skins[0].inverse_bind.push_back(a.nodes[ik_node].local_matrix().inverse());
  Clip clip;
  clip.name = "nod";
  AnimationSampler s;
  s.input = {0.0, 1.0};
  const Vec3 t = a.nodes[node_named(a, "neck")].translation;
  s.output = {t.x(), t.y(), t.z(), t.x(), t.y() + 0.1, t.z()};
  s.components = 3;
  clip.samplers.push_back(s);
  clip.channels.push_back({node_named(a, "neck"), ChannelPath::Translation, 0});
  clip.duration = 1.0;
  a.clips.push_back(clip);
  return a;
}

TEST(DegreesOfFreedom, ReadFromTheRig) {
  const RiggedAsset a = detached_foot_creature();
  const DegreesOfFreedom dof = degrees_of_freedom(a);
  std::vector<std::string> names;
  for (const TranslatedBone& t : dof.translated) names.push_back(a.nodes[t.node].name);
  EXPECT_EQ(names, (std::vector<std::string>{"neck", "ik_ctrl"}));
  EXPECT_EQ(dof.translated[0].reason, TranslationReason::Clips);
  EXPECT_EQ(dof.translated[0].clips, 1);
  EXPECT_EQ(dof.translated[1].reason, TranslationReason::DetachedRoot);
  EXPECT_TRUE(dof.translated[1].root);
  const std::vector<std::string> lines = describe(a, dof);
  ASSERT_EQ(lines.size(), 3u);
  EXPECT_NE(lines[1].find("translation in 1 of 1 clips"), std::string::npos) << lines[1];
  EXPECT_NE(lines[2].find("separate skeleton roots"), std::string::npos) << lines[2];
  // Options: off, and an explicit list (unknown names are bad input).
  DegreesOfFreedomOptions off;
  off.translate = false;
  EXPECT_TRUE(degrees_of_freedom(a, off).translated.empty());
  DegreesOfFreedomOptions chosen;
  chosen.translate_bones = {"tail"};
  ASSERT_EQ(degrees_of_freedom(a, chosen).translated.size(), 1u);
  EXPECT_EQ(degrees_of_freedom(a, chosen).translated[0].node, node_named(a, "tail"));
  chosen.translate_bones = {"no_such_bone"};
  EXPECT_THROW(degrees_of_freedom(a, chosen), InvalidInput);
  // A rig whose clips translate nothing and has one skeleton gets none.
  EXPECT_TRUE(degrees_of_freedom(test::make_test_creature()).translated.empty());
  // The procedural quadruped's clips move only its main root (root motion), which the
  // global translation carries.
  const RiggedAsset quad = make_example_quadruped();
  const DegreesOfFreedom qd = degrees_of_freedom(quad);
  EXPECT_TRUE(qd.translated.empty());
  EXPECT_GT(qd.main_root_clips, 0);
}

struct TranslationFixture : ::testing::Test {
  RiggedAsset asset = detached_foot_creature();
  Articulation model{asset, rest_state(asset), degrees_of_freedom(asset)};
  std::vector<FitView> views;
  FitParameters p;
  void SetUp() override {
    ASSERT_EQ(model.translated_count(), 2);
    ASSERT_FALSE(model.seams().empty());
    std::mt19937 rng(4);
    p = test::random_parameters(model.bone_count(), rng, 0.3);
    std::uniform_real_distribution<double> u(-0.1, 0.1);
    for (int k = 0; k < model.translated_count(); ++k) p.D.push_back(random_vec3(u, rng));
    FitParameters target = test::random_parameters(model.bone_count(), rng, 0.5);
    target.D.assign(model.translated_count(), Vec3(0.05, -0.02, 0.03));
    ChainState st;
    chain_forward_matrices(model, target, st);
    chain_forward_vertices(model, st);
    for (double az : {20.0, 140.0}) {
      FitView v;
      v.camera = orbit_camera(Vec3(0, 1, 0.3), 4.0, az, 25);
      v.clusters = bone_correspondence(
                       model.vertex_bone(), model.bone_count(),
                       exact_matches(v.camera, st.y,
                                     visible_vertices(v.camera, st.y, model.skinning().triangles)))
                       .clusters;
      views.push_back(v);
    }
  }
};

TEST_F(TranslationFixture, ChainMatchesTheRigWithTranslatedLocals) {
  // D moves the node's local translation by unit * D in the parent's frame.
  ChainState st;
  chain_forward_matrices(model, p, st);
  chain_forward_vertices(model, st);
  RigState moved = rest_state(asset);
  Pose pose;
  pose.rotations.assign(asset.nodes.size(), Vec3::Zero());
  for (int b = 0; b < model.bone_count(); ++b) pose.rotations[model.bone_node()[b]] = p.A[b];
  for (int k = 0; k < model.translated_count(); ++k) {
    LocalTransform& l = moved.locals[model.bone_node()[model.translated_bone()[k]]];
    const Vec3 d = model.translation_unit()[k] * p.D[k];
    if (l.use_matrix)
      l.matrix.topRightCorner<3, 1>() += d;
    else
      l.translation += d;
  }
  pose.global = p.T;
  const auto ref = skin_asset(asset, model.skinning(), topological_order(asset), moved, pose);
  double err = 0.0;
  for (std::size_t v = 0; v < ref.size(); ++v) err = std::max(err, (ref[v] - st.y[v]).norm());
  EXPECT_LT(err, 1e-12);
}

TEST_F(TranslationFixture, ToPoseCarriesTranslationsIntoThePoseAndTheFrozenNodes) {
  // The one conversion of D: to_pose's node offsets give the chain's vertices through the
  // rig's own skinning, and so do the nodes freeze_pose writes (what posed.glb holds).
  ChainState st;
  chain_forward_matrices(model, p, st);
  chain_forward_vertices(model, st);
  const Pose pose = to_pose(model, p);
  ASSERT_EQ(pose.translations.size(), asset.nodes.size());
  const std::vector<int> order = topological_order(asset);
  const auto direct = skin_asset(asset, model.skinning(), order, rest_state(asset), pose);
  const RiggedAsset frozen = freeze_pose(asset, rest_state(asset), pose);
  Pose placed;
  placed.global = p.T;
  const auto via_nodes = skin_asset(frozen, prepare_skinning(frozen), topological_order(frozen),
                                    rest_state(frozen), placed);
  double err = 0.0, err_nodes = 0.0;
  for (std::size_t v = 0; v < st.y.size(); ++v) {
    err = std::max(err, (direct[v] - st.y[v]).norm());
    err_nodes = std::max(err_nodes, (via_nodes[v] - st.y[v]).norm());
  }
  EXPECT_LT(err, 1e-12);
  EXPECT_LT(err_nodes, 1e-12);
  FitParameters short_d = p;
  short_d.D.pop_back();
  EXPECT_THROW(to_pose(model, short_d), InvalidInput);
}

TEST_F(TranslationFixture, EveryTermMatchesFiniteDifferences) {
  const VecX x = pack(p);
  ASSERT_EQ(x.size(), model.parameter_count());
  // Each term alone, then everything together (lambda_BC = 0 turns the views off).
  struct Case {
    const char* name;
    double bc, rp, tp, seam;
  };
  for (const Case& c : {Case{"bc", 1, 0, 0, 0}, Case{"tp", 0, 0, 10, 0}, Case{"seam", 0, 0, 0, 1e6},
                        Case{"all", 1, 100, 10, 1e6}}) {
    LossOptions lo;
    lo.lambda_bc = c.bc;
    lo.lambda_rp = c.rp;
    lo.lambda_tp = c.tp;
    lo.lambda_seam = c.seam;
    FitObjective obj(model, views, nullptr, lo);
    VecX g;
    const LossTerms t = obj.evaluate(x, &g);
    EXPECT_GT(t.total, 0.0) << c.name;
    const VecX fd =
        central_differences([&](const VecX& y) { return obj.evaluate(y, nullptr).total; }, x);
    EXPECT_LT(relative_error(g, fd), 1e-5) << c.name;
    // The translation block is exercised.
    EXPECT_GT(g.tail(3 * model.translated_count()).norm(), 0.0) << c.name;
  }
}

TEST_F(TranslationFixture, SeamGapIsZeroAtRestAndGrowsWhenTheControllerMoves) {
  FitParameters q = rest_parameters(model, Similarity{});
  ChainState st;
  chain_forward_matrices(model, q, st);
  EXPECT_LT(seam_loss(model, st, 1.0, nullptr).max_gap, 1e-12);
  const int ik = 1;  // ik_ctrl, after neck in bone order
  ASSERT_EQ(asset.nodes[model.bone_node()[model.translated_bone()[ik]]].name, "ik_ctrl");
  q.D[ik] = Vec3(0.0, 0.0, 0.05);
  chain_forward_matrices(model, q, st);
  // The foot moves 5% of the body length away from the leg: a vertex weighted w by the foot
  // is dragged w * 5% from the leg (the fixture's largest foot weight on a leg vertex is 0.45 *
  // 7/8, on its tube's last ring).
  const double gap = seam_loss(model, st, 1.0, nullptr).max_gap;
  EXPECT_NEAR(gap, 0.05 * 0.45 * 7.0 / 8.0, 1e-6);
  // The same move under a similarity gives the same gap (body-length units).
  q.T = Similarity::from_yaw(2.0, 40.0, Vec3(1, 2, 3));
  chain_forward_matrices(model, q, st);
  EXPECT_NEAR(seam_loss(model, st, 1.0, nullptr).max_gap, gap, 1e-12);
}

TEST_F(TranslationFixture, FitRecoversTranslatedTargetsAndKeepsTheFootOn) {
  FitOptions o;
  o.steps = 300;
  FitParameters start = rest_parameters(model, Similarity{});
  const FitResult r = fit(model, views, nullptr, start, o);
  EXPECT_FALSE(r.diverged);
  EXPECT_LT(r.terms.bc, r.log.front().terms.bc * 0.05);
  EXPECT_LT(r.terms.seam_gap, 0.01);
}

TEST(Translations, RigWithoutTranslationsBehavesExactlyAsRotationsOnly) {
  const RiggedAsset asset = make_example_quadruped();
  const Articulation plain(asset, rest_state(asset));
  const Articulation with_dof(asset, rest_state(asset), degrees_of_freedom(asset));
  EXPECT_EQ(with_dof.translated_count(), 0);
  EXPECT_EQ(with_dof.parameter_count(), packed_size(plain.bone_count()));
  EXPECT_TRUE(with_dof.seams().empty());
  // Same targets, same start: the same fit to the last bit.
  std::mt19937 rng(5);
  const FitParameters target = test::random_parameters(plain.bone_count(), rng, 0.3);
  ChainState st;
  chain_forward_matrices(plain, target, st);
  chain_forward_vertices(plain, st);
  FitView v;
  v.camera = orbit_camera(Vec3(0, 0.5, 0), 4.0, 30, 25);
  v.clusters = bone_correspondence(
                   plain.vertex_bone(), plain.bone_count(),
                   exact_matches(v.camera, st.y,
                                 visible_vertices(v.camera, st.y, plain.skinning().triangles)))
                   .clusters;
  FitOptions o;
  o.steps = 50;
  const FitParameters start = rest_parameters(plain.bone_count(), Similarity{});
  const FitResult a = fit(plain, {v}, nullptr, start, o);
  const FitResult b = fit(with_dof, {v}, nullptr, start, o);
  EXPECT_TRUE(pack(a.parameters) == pack(b.parameters));
  EXPECT_EQ(a.terms.total, b.terms.total);
  EXPECT_EQ(b.terms.tp, 0.0);
  EXPECT_EQ(b.terms.seam, 0.0);
}

}  // namespace
}  // namespace a3syn
