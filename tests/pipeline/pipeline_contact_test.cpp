// When the pipeline pulls towards contact (PipelineOptions::contact, issue 12): with exact
// evidence of an object hovering above the ground, the `touching` rule leaves it at the height
// the views show, where the paper's `always` pull drags it down; a grounded target still ends
// on the ground, touching it without going through.
#include <gtest/gtest.h>

#include <limits>

#include "a3syn/examples/example_quadruped.h"
#include "a3syn/examples/example_scene.h"
#include "a3syn/pipeline/correspondence.h"
#include "a3syn/pipeline/oracle_source.h"
#include "a3syn/pipeline/pipeline.h"
#include "a3syn/pipeline/placement.h"
#include "a3syn/rig/clip_sampling.h"
#include "a3syn/rig/posed_mesh.h"

using namespace a3syn;

namespace {

struct Hover {
  RiggedAsset rig = make_example_quadruped();
  TriangleMesh scene = make_example_scene("meadow");
  PipelineOptions options;
  PreparedScene job;
  double body_length = 0;
  Hover() {
    options.image_size = 128;
    options.sdf.resolution = 48;
    PlacementOptions p;
    p.yaw_deg = 30;
    const std::vector<Vec3> rest = posed_mesh(rig, rest_state(rig)).vertices;
    job = prepare_scene(rig, scene, place_object(rest, p), options);
    Vec3 lo = job.rest.vertices.front(), hi = lo;
    for (const Vec3& x : job.rest.vertices) lo = lo.cwiseMin(x), hi = hi.cwiseMax(x);
    body_length = (hi - lo).maxCoeff();
  }
  //! The target: `clip` at t = 0.5 s, the rest placement raised by `lift` body lengths.
  CaseTarget target(const std::string& clip, double lift) const {
    CaseTarget t{clip, 0.5, job.placement};
    t.placement.translation.y() += lift * body_length;
    return t;
  }
  double lowest(const std::vector<Vec3>& v) const {
    double m = std::numeric_limits<double>::infinity();
    for (const Vec3& x : v) m = std::min(m, job.sdf.sample(x));
    return m;
  }
  double lowest_of(const CaseTarget& t) const {
    Pose pose;
    pose.global = t.placement;
    return lowest(posed_mesh(rig, sample_clip(rig, t.clip, t.time), pose).vertices);
  }
  PipelineResult run(const CaseTarget& t, ContactPull rule) {
    OracleProposalSource oracle(rig, scene, t, 1);
    IdsCorrespondence ids;
    PipelineServices svc{&oracle, &ids, nullptr, nullptr, {}, {}};
    PipelineOptions o = options;
    o.contact.rule = rule;
    return run_pipeline(job, "a dog", svc, o);
  }
  double lowest_of(const PipelineResult& r) const {
    return lowest(posed_mesh(rig, rest_state(rig), r.pose).vertices);
  }
};

}  // namespace

TEST(PipelineContact, HoveringTargetStaysAtItsHeightWhenTouchingDecides) {
  Hover h;
  const CaseTarget t = h.target("walk", 0.3);
  const double height = h.lowest_of(t);
  ASSERT_GT(height, 0.2 * h.body_length);
  const PipelineResult r = h.run(t, ContactPull::touching);
  EXPECT_NEAR(h.lowest_of(r), height, 0.05 * h.body_length);
  EXPECT_EQ(r.metrics.contact, 0.0);
  EXPECT_FALSE(r.settle.value("moved", true));
  // Every stage-2 round saw the gap and left the pull off.
  for (const nlohmann::json& s : r.stages) {
    if (s.contains("contact_pull")) {
      EXPECT_FALSE(s["contact_pull"].get<bool>()) << s.value("name", "");
    }
  }
}

TEST(PipelineContact, PaperPullDragsTheHoveringTargetDown) {
  Hover h;
  const CaseTarget t = h.target("walk", 0.3);
  const PipelineResult r = h.run(t, ContactPull::always);
  EXPECT_LT(h.lowest_of(r), h.lowest_of(t) - 0.05 * h.body_length);
}

TEST(PipelineContact, GroundedTargetStillReachesContact) {
  Hover h;
  const CaseTarget t = h.target("graze", 0.0);
  ASSERT_LT(h.lowest_of(t), 0.02 * h.body_length);
  const PipelineResult r = h.run(t, ContactPull::touching);
  EXPECT_EQ(r.metrics.contact, 1.0);
  EXPECT_GE(r.metrics.non_collision, 0.99);
  EXPECT_LT(std::abs(h.lowest_of(r)), 0.01 * h.body_length);
}
