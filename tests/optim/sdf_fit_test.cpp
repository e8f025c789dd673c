// The SDF term in a whole fit (DESIGN.md 5): from a start sunk into the ground it pushes the
// object out, from a floating start it pulls it down; both end in contact without
// penetration. L_BC is weighted 0, so only the scene term moves the object; the ground is
// the scene kit's, through the scene SDF the pipeline builds.
#include <gtest/gtest.h>

#include <cstdio>

#include "a3syn/bench/synthetic_targets.h"
#include "a3syn/core/bounding_box.h"
#include "a3syn/examples/example_quadruped.h"
#include "a3syn/examples/example_scene.h"
#include "a3syn/optim/fit.h"
#include "a3syn/scene/metrics.h"
#include "a3syn/scene/scene_sdf_field.h"

namespace a3syn {
namespace {

struct GroundFit : ::testing::Test {
  RiggedAsset asset = make_example_quadruped();
  Articulation model{asset, rest_state(asset)};
  SceneSdf sdf;
  std::vector<FitView> views;
  double lowest = 0.0;  //!< lowest rest vertex (y) at the identity similarity

  void SetUp() override {
    const int B = model.bone_count();
    ChainState st;
    chain_forward_matrices(model, rest_parameters(B, Similarity{}), st);
    chain_forward_vertices(model, st);
    const BoundingBox box = bounding_box(st.y);
    lowest = box.lo.y();
    SdfOptions o;
    o.resolution = 64;
    o.around = Vec3(box.center().x(), 0.0, box.center().z());
    o.radius = box.size().maxCoeff();
    sdf = build_scene_sdf(make_ground(2.0), o);
    FitView v;
    v.camera = orbit_camera(box.center(), 3.0 * box.diagonal(), 30.0, 20.0);
    v.clusters = bone_correspondence(
                     model.vertex_bone(), B,
                     exact_matches(v.camera, st.y,
                                   visible_vertices(v.camera, st.y, model.skinning().triangles)))
                     .clusters;
    views.push_back(v);
  }
  //! The rest pose with its lowest vertex at height dy above the ground.
  FitParameters start(double dy) const {
    Similarity T;
    T.translation = Vec3(0.0, dy - lowest, 0.0);
    return rest_parameters(model.bone_count(), T);
  }
  PhysicalMetrics metrics(const FitParameters& p) const {
    ChainState st;
    chain_forward_matrices(model, p, st);
    chain_forward_vertices(model, st);
    // Adam moves the translation by about its learning rate per step, so the object ends
    // within one step of the ground: contact and penetration are judged at that tolerance.
    MetricOptions m;
    m.tolerance = FitOptions{}.learning_rates.translation;
    return physical_metrics(sdf, st.y, m);
  }
  FitResult run(double dy) const {
    const SceneSdfField field(sdf);
    FitOptions o;
    o.loss.lambda_bc = 0.0;
    return fit(model, views, &field, start(dy), o);
  }
};

TEST_F(GroundFit, SunkStartEndsOutOfTheGroundAndTouching) {
  const PhysicalMetrics before = metrics(start(-0.1));
  EXPECT_LT(before.non_collision, 0.9) << "the start must be well into the ground";
  const FitResult r = run(-0.1);
  ASSERT_FALSE(r.diverged) << r.message;
  const PhysicalMetrics after = metrics(r.parameters);
  std::printf("[ numbers  ] sunk start: non-collision %.4f -> %.4f, contact %.0f -> %.0f\n",
              before.non_collision, after.non_collision, before.contact, after.contact);
  EXPECT_GE(after.non_collision, 0.99);
  EXPECT_EQ(after.contact, 1.0);
}

TEST_F(GroundFit, FloatingStartEndsTouching) {
  const PhysicalMetrics before = metrics(start(0.2));
  EXPECT_EQ(before.contact, 0.0) << "the start must float";
  const FitResult r = run(0.2);
  ASSERT_FALSE(r.diverged) << r.message;
  EXPECT_TRUE(r.log.front().terms.sdf_pulling);
  const PhysicalMetrics after = metrics(r.parameters);
  std::printf("[ numbers  ] floating start: non-collision %.4f -> %.4f, contact %.0f -> %.0f\n",
              before.non_collision, after.non_collision, before.contact, after.contact);
  EXPECT_EQ(after.contact, 1.0);
  EXPECT_GE(after.non_collision, 0.99);
}

}  // namespace
}  // namespace a3syn
