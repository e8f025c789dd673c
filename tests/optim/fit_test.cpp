// The optimisation loop: recovery on the in-code creature, divergence handling, joint-limit
// hook, epsilon view filter, Adam groups, file formats and bad input.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <nlohmann/json.hpp>

#include "a3syn/bench/synthetic_targets.h"
#include "a3syn/core/bounding_box.h"
#include "a3syn/core/errors.h"
#include "a3syn/optim/convergence_plot.h"
#include "a3syn/optim/fit.h"
#include "a3syn/optim/targets_io.h"
#include "a3syn/optim/view_filter.h"
#include "test_rig.h"

namespace a3syn {
namespace {

struct Creature : ::testing::Test {
  RiggedAsset asset = test::make_test_creature();
  Articulation model{asset, rest_state(asset)};
  FitParameters target;
  std::vector<Vec3> target_joints;
  std::vector<TargetView> target_views;
  std::vector<FitView> views;
  double body = 0.0;

  void SetUp() override {
    std::mt19937 rng(11);
    target = test::random_parameters(model.bone_count(), rng, 0.5);
    target.T = Similarity::from_yaw(1.0, 40.0, Vec3(0.2, 0.0, -0.1));
    ChainState st;
    chain_forward_matrices(model, target, st);
    chain_forward_vertices(model, st);
    target_joints = bone_positions(model, st);
    const BoundingBox box = bounding_box(st.y);
    body = box.longest_side();
    for (double az : {10.0, 100.0, 190.0, 280.0}) {
      TargetView tv;
      tv.camera = orbit_camera(box.center(), 2.5 * box.diagonal(), az, 25.0);
      tv.matches = exact_matches(tv.camera, st.y,
                                 visible_vertices(tv.camera, st.y, model.skinning().triangles));
      target_views.push_back(tv);
      views.push_back(
          {tv.camera,
           bone_correspondence(model.vertex_bone(), model.bone_count(), tv.matches).clusters});
    }
  }
  FitParameters start() const {
    FitParameters p =
        rest_parameters(model.bone_count(), Similarity::from_yaw(1.0, 60.0, target.T.translation));
    return p;
  }
  double joint_error(const FitParameters& p) const {
    ChainState st;
    chain_forward_matrices(model, p, st);
    const auto j = bone_positions(model, st);
    double e = 0;
    for (std::size_t b = 0; b < j.size(); ++b) e += (j[b] - target_joints[b]).norm();
    return e / j.size() / body;
  }
};

TEST_F(Creature, RecoversTheTargetFromExactTargets) {
  FitOptions o;
  o.steps = 200;
  const FitResult s1 = fit(model, {views[0]}, nullptr, start(), o);
  o.steps = 100;
  const FitResult s2 = fit(model, views, nullptr, s1.parameters, o);
  EXPECT_FALSE(s2.diverged) << s2.message;
  EXPECT_GT(joint_error(start()), 0.05);
  EXPECT_LT(joint_error(s2.parameters), 0.02) << "single view " << joint_error(s1.parameters);
  // The log has every step, with the terms and the angles, and the loss went down.
  ASSERT_EQ(s1.log.size(), 201u);
  EXPECT_EQ(s1.log.back().bone_angle_deg.size(), static_cast<std::size_t>(model.bone_count()));
  EXPECT_LT(s1.log.back().terms.total, 0.1 * s1.log.front().terms.total);
  EXPECT_NEAR(s1.log.back().terms.total, s1.terms.total, 1e-12);
  const ViewFilterResult f = filter_views(view_losses(model, views, s1.parameters));
  EXPECT_EQ(f.status, ViewFilterStatus::ok);
  for (bool kept : f.kept) EXPECT_TRUE(kept);
}

TEST_F(Creature, EpsilonDropsAViewAndNoneLeftIsAStatus) {
  // At the target pose exact targets give L_BC = 0; every cluster of a view shifted by
  // (dx, 0) gives exactly dx^2. 60 px: 3600 >= 1000; 31 px: 961 < 1000.
  std::vector<FitView> v = views;
  for (BoneCluster& c : v[1].clusters) c.target += Vec2(31, 0);
  for (BoneCluster& c : v[2].clusters) c.target += Vec2(60, 0);
  const std::vector<double> losses = view_losses(model, v, target);
  ASSERT_EQ(losses.size(), 4u);
  EXPECT_NEAR(losses[0], 0.0, 1e-9);
  EXPECT_NEAR(losses[1], 961.0, 1e-6);
  EXPECT_NEAR(losses[2], 3600.0, 1e-6);
  const ViewFilterResult r = filter_views(losses);
  EXPECT_EQ(r.status, ViewFilterStatus::ok);
  EXPECT_EQ(r.kept, (std::vector<bool>{true, true, false, true}));
  EXPECT_TRUE(r.note.empty()) << r.note;
  // fit() optimises over exactly the views it is given.
  FitOptions o;
  o.steps = 0;
  const FitResult kept = fit(model, kept_views(v, r.kept), nullptr, target, o);
  EXPECT_NEAR(kept.terms.bc, 961.0 / 3.0, 1e-6);
  const FitResult all = fit(model, v, nullptr, target, o);
  EXPECT_NEAR(all.terms.bc, (961.0 + 3600.0) / 4.0, 1e-6);
  // Every view shifted: nothing passes, reported as a status.
  for (FitView& fv : v)
    for (BoneCluster& c : fv.clusters) c.target += Vec2(60, 0);
  const ViewFilterResult none = filter_views(view_losses(model, v, target));
  EXPECT_EQ(none.status, ViewFilterStatus::none_passed);
  EXPECT_EQ(none.kept, std::vector<bool>(4, false));
  EXPECT_NE(none.note.find("no view"), std::string::npos) << none.note;
}

TEST(ViewFilter, EpsilonIsStrictAndTheRescueRuleIsOffByDefault) {
  // Losses at, just below and far above epsilon; a non-finite loss never passes.
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const ViewFilterResult r = filter_views({999.0, 1000.0, 2500.0, nan});
  EXPECT_EQ(r.kept, (std::vector<bool>{true, false, false, false}));
  EXPECT_EQ(r.status, ViewFilterStatus::ok);
  EXPECT_TRUE(r.note.empty());
  // The robust preset's rescue rule: one of four kept, so views below 3 * epsilon join.
  const ViewFilterResult rescued =
      filter_views({999.0, 1000.0, 2500.0, nan}, robust_view_filter_options());
  EXPECT_EQ(rescued.kept, (std::vector<bool>{true, true, true, false}));
  EXPECT_NE(rescued.note.find("view 1 2"), std::string::npos) << rescued.note;
  // It does not fire while two views pass, nor for two views in all.
  ViewFilterOptions o = robust_view_filter_options();
  EXPECT_EQ(filter_views({10.0, 20.0, 2500.0}, o).kept, (std::vector<bool>{true, true, false}));
  EXPECT_EQ(filter_views({10.0, 2500.0}, o).kept, (std::vector<bool>{true, false}));
  // Nothing passes (or nothing given): a status, never an exception.
  EXPECT_EQ(filter_views({1500.0, 4000.0}).status, ViewFilterStatus::none_passed);
  EXPECT_EQ(filter_views({}).status, ViewFilterStatus::none_passed);
  o.epsilon = 5000.0;
  EXPECT_EQ(filter_views({1500.0, 4000.0}, o).status, ViewFilterStatus::ok);
  EXPECT_THROW(kept_views({}, {true}), InvalidInput);
}

TEST_F(Creature, DivergingFitStopsAndKeepsTheLastGoodParameters) {
  // A floor far below pulls the object down; below y = -0.3 the field turns NaN.
  const FunctionSdf bad([](const Vec3& x, Vec3* g) {
    if (g) *g = Vec3::UnitY();
    return x.y() < -0.3 ? std::numeric_limits<double>::quiet_NaN() : x.y() + 5.0;
  });
  FitOptions o;
  o.steps = 500;
  o.learning_rates.translation = 0.05;
  const FitResult r = fit(model, {views[0]}, &bad, start(), o);
  ASSERT_TRUE(r.diverged);
  EXPECT_NE(r.message.find("diverged at step"), std::string::npos) << r.message;
  EXPECT_LT(r.steps_done, 500);
  EXPECT_TRUE(pack(r.parameters).allFinite());
  EXPECT_TRUE(std::isfinite(r.terms.total));
  // The kept parameters are those of the last logged step, whose loss was finite.
  EXPECT_EQ(r.log.back().step, r.steps_done);
  FitObjective obj(model, {views[0]}, &bad);
  EXPECT_TRUE(std::isfinite(obj.evaluate(pack(r.parameters), nullptr).total));
  // Exploding (finite) losses stop too: below y = -0.3 the field reports a huge penetration.
  const FunctionSdf steep([](const Vec3& x, Vec3* g) {
    if (g) *g = Vec3::UnitY();
    return x.y() < -0.3 ? -1e30 : x.y() + 5.0;
  });
  const FitResult r2 = fit(model, {views[0]}, &steep, start(), o);
  ASSERT_TRUE(r2.diverged);
  EXPECT_NE(r2.message.find("above the limit"), std::string::npos) << r2.message;
  EXPECT_LT(r2.terms.total, 1e20);
  EXPECT_TRUE(pack(r2.parameters).allFinite());
}

TEST_F(Creature, JointLimitHookClampsAngles) {
  FitOptions o;
  o.steps = 50;
  o.max_bone_angle.assign(model.bone_count(), 0.05);
  const FitResult r = fit(model, {views[0]}, nullptr, start(), o);
  for (const Vec3& a : r.parameters.A) EXPECT_LE(a.norm(), 0.05 + 1e-12);
  o.max_bone_angle.assign(2, 0.05);
  EXPECT_THROW(fit(model, {views[0]}, nullptr, start(), o), InvalidInput);
}

TEST_F(Creature, FixedTranslationDirectionKeepsThatComponent) {
  FitOptions o;
  o.steps = 60;
  const Vec3 axis = views[0].camera.viewing_direction();
  EXPECT_NEAR(axis.norm(), 1.0, 1e-12);
  const FitParameters p0 = start();
  const FitResult free = fit(model, {views[0]}, nullptr, p0, o);
  o.fixed_translation_direction = 3.0 * axis;  // any length: only the direction counts
  const FitResult fixed = fit(model, {views[0]}, nullptr, p0, o);
  const double moved = (fixed.parameters.T.translation - p0.T.translation).norm();
  EXPECT_GT(moved, 1e-4);  // it still moves across the view
  EXPECT_NEAR(axis.dot(fixed.parameters.T.translation - p0.T.translation), 0.0, 1e-12);
  EXPECT_GT(std::abs(axis.dot(free.parameters.T.translation - p0.T.translation)), 1e-6);
  o.fixed_translation_direction = Vec3(std::nan(""), 0, 0);
  EXPECT_THROW(fit(model, {views[0]}, nullptr, p0, o), InvalidInput);
}

TEST(Adam, EachGroupMovesByItsLearningRateOnTheFirstStep) {
  const int B = 2;
  const auto groups = parameter_groups(B);
  Adam adam(packed_size(B), groups);
  VecX x = VecX::Zero(packed_size(B));
  VecX g = VecX::Constant(packed_size(B), 3.0);
  adam.step(x, g);
  for (const ParameterGroup& gr : groups)
    for (int i = gr.begin; i < gr.begin + gr.size; ++i)
      EXPECT_NEAR(x[i], -gr.learning_rate, 1e-8 * gr.learning_rate);  // eps/|g| off
  EXPECT_NEAR(x[3 * B + 6], -1e-5, 1e-13);
  EXPECT_NEAR(x[0], -1e-2, 1e-10);
  EXPECT_THROW(Adam(packed_size(B), {{"a", 0, 3, 0.1}}), InvalidInput);
}

TEST(Parameters, PackRoundTrip) {
  std::mt19937 rng(5);
  const FitParameters p = test::random_parameters(4, rng);
  const FitParameters q = unpack(pack(p), 4);
  for (int b = 0; b < 4; ++b) EXPECT_EQ(p.A[b], q.A[b]);
  EXPECT_EQ(p.T.translation, q.T.translation);
  EXPECT_EQ(p.T.log_scale, q.T.log_scale);
  EXPECT_THROW(unpack(VecX::Zero(5), 4), InvalidInput);
}

TEST_F(Creature, TargetsFileRoundTripAndBadInput) {
  const nlohmann::json j = targets_to_json(target_views, model);
  const auto back = parse_targets(j, model, "T.json");
  ASSERT_EQ(back.size(), target_views.size());
  EXPECT_EQ(back[1].matches.size(), target_views[1].matches.size());
  EXPECT_LT((back[1].camera.R - target_views[1].camera.R).norm(), 1e-12);
  EXPECT_EQ(back[1].matches[3].pixel, target_views[1].matches[3].pixel);
  auto expect_invalid = [&](nlohmann::json bad, const std::string& part) {
    try {
      parse_targets(bad, model, "T.json");
      ADD_FAILURE() << "no error for " << part;
    } catch (const InvalidInput& e) {
      EXPECT_NE(std::string(e.what()).find(part), std::string::npos) << e.what();
      EXPECT_NE(std::string(e.what()).find("T.json"), std::string::npos) << e.what();
    }
  };
  nlohmann::json b = j;
  b["views"][0]["bones"] = nlohmann::json::array();
  for (std::size_t i = 0; i < b["views"][0]["vertices"].size(); ++i)
    b["views"][0]["bones"].push_back("tail");
  b["views"][0]["bones"][2] = "wing";
  expect_invalid(b, "bone \"wing\" does not exist");
  b = j;
  b["views"][1]["pixels"][4][0] = nullptr;  // how JSON writers spell NaN
  expect_invalid(b, "pixel is not a finite number");
  b = j;
  b["views"][0]["vertices"] = nlohmann::json::array();
  b["views"][0]["pixels"] = nlohmann::json::array();
  expect_invalid(b, "view is empty");
  b = j;
  b["views"][0]["vertices"][0] = 100000;
  expect_invalid(b, "out of range");
  b = j;
  b["views"] = nlohmann::json::array();
  expect_invalid(b, "\"views\" is empty");
  b = j;
  b["views"][0]["camera"].erase("fx");
  expect_invalid(b, "missing \"fx\"");
  // Placement: the cases' form and bone names.
  const nlohmann::json pl = {{"scale", 2.0},
                             {"yaw_deg", 90},
                             {"translation", {1, 2, 3}},
                             {"bones", {{"neck", {0.1, 0, 0}}}}};
  const FitParameters p = parse_placement(pl, model, "P.json");
  EXPECT_NEAR(p.T.scale(), 2.0, 1e-12);
  EXPECT_NEAR(p.A[2].x(), 0.1, 1e-15);
  EXPECT_THROW(parse_placement({{"translation", {1, 2, 3}}, {"bones", {{"wing", {0, 0, 0}}}}},
                               model, "P.json"),
               InvalidInput);
}

TEST_F(Creature, EmptyViewsAreRejected) {
  EXPECT_THROW(fit(model, {}, nullptr, start()), InvalidInput);
  EXPECT_THROW(fit(model, {FitView{views[0].camera, {}}}, nullptr, start()), InvalidInput);
  BoneCluster bad;
  bad.bone = 99;
  bad.vertices = {0};
  EXPECT_THROW(fit(model, {FitView{views[0].camera, {bad}}}, nullptr, start()), InvalidInput);
}

TEST_F(Creature, ConvergencePlotDrawsEveryBone) {
  FitOptions o;
  o.steps = 30;
  const FitResult r = fit(model, {views[0]}, nullptr, start(), o);
  const Image img = plot_bone_angles(r.log);
  EXPECT_EQ(img.width, 1200);
  EXPECT_EQ(img.channels, 3);
  int coloured = 0;
  for (std::size_t i = 0; i < img.pixel_count(); ++i) {
    const auto* px = &img.data[i * 3];
    if (px[0] != px[1] || px[1] != px[2]) ++coloured;
  }
  EXPECT_GT(coloured, 500);
  EXPECT_THROW(plot_bone_angles({}), InvalidInput);
}

// A phase marks its first step with a dashed line in both panels: the plot with a phase at
// step 15 differs from the one without it in two columns of short dark dashes, and only there
// and in the labels above them.
TEST_F(Creature, ConvergencePlotMarksPhases) {
  FitOptions o;
  o.steps = 30;
  const FitResult r = fit(model, {views[0]}, nullptr, start(), o);
  PlotOptions with;
  with.phases = {{0, "stage 1"}, {15, "round 1"}};
  const Image plain = plot_bone_angles(r.log), marked = plot_bone_angles(r.log, with);
  std::vector<int> changed_in_column(plain.width, 0);
  for (int y = 0; y < plain.height; ++y)
    for (int x = 0; x < plain.width; ++x)
      if (plain.at(x, y, 0) != marked.at(x, y, 0) || plain.at(x, y, 2) != marked.at(x, y, 2))
        ++changed_in_column[x];
  // Columns with a long run of changes: the dashed lines (two per phase, one per panel).
  int lines = 0;
  for (int x = 0; x < plain.width; ++x)
    if (changed_in_column[x] > 100) ++lines;
  EXPECT_GE(lines, 4);
  EXPECT_LE(lines, 8);  // a line may round onto two columns, nothing else is that tall
}

}  // namespace
}  // namespace a3syn
