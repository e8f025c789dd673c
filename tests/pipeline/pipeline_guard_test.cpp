// The guards against fits that wrong matches pull off (docs/presets.md): bone trimming takes a
// bone matched far from where the rest of its view goes out of the fit, and a stage whose fit
// ends far above epsilon is refused. Fixtures in code: the built-in quadruped, clip proposals,
// exact matches with one bone's (or every) match moved on purpose.
#include <gtest/gtest.h>

#include <random>

#include "a3syn/core/errors.h"
#include "a3syn/core/random_vec.h"
#include "a3syn/examples/example_quadruped.h"
#include "a3syn/examples/example_scene.h"
#include "a3syn/optim/articulation.h"
#include "a3syn/optim/bone_trim.h"
#include "a3syn/pipeline/clip_source.h"
#include "a3syn/pipeline/pipeline.h"
#include "a3syn/pipeline/placement.h"
#include "a3syn/rig/degrees_of_freedom.h"
#include "a3syn/rig/posed_mesh.h"
#include "small_options.h"

using namespace a3syn;

namespace {

struct Fixture {
  RiggedAsset rig = make_example_quadruped();
  TriangleMesh scene = make_example_scene("meadow");
  PipelineOptions options = test::small_pipeline_options();
  PreparedScene job;
  std::vector<int> vertex_bone;
  Fixture() {
    options.stage2.rounds = 0;  // stage 1 alone: one view, where one wrong bone matters most
    PlacementOptions p;
    p.yaw_deg = 30;
    job = prepare_scene(rig, scene, place_object(posed_mesh(rig, rest_state(rig)).vertices, p),
                        options);
    vertex_bone =
        Articulation(rig, rest_state(rig), degrees_of_freedom(rig, options.dof)).vertex_bone();
  }
  //! The smallest bone with at least 10 vertices (a paw, an ear): a part the rest of the
  //! body does not have to follow.
  int small_bone() const {
    std::vector<int> count;
    for (int b : vertex_bone)
      if (b >= 0) {
        if (b >= static_cast<int>(count.size())) count.resize(b + 1, 0);
        ++count[b];
      }
    int best = -1;
    for (std::size_t b = 0; b < count.size(); ++b)
      if (count[b] >= 10 && (best < 0 || count[b] < count[best])) best = static_cast<int>(b);
    return best;
  }
};

//! Exact matches, except that those of one bone are moved by shift pixels; bone -1: every
//! match goes to a random pixel of the view (seeded by its vertex).
class MovedMatches : public Correspondence {
 public:
  MovedMatches(const std::vector<int>& vertex_bone, int bone, Vec2 shift)
      : vertex_bone_(vertex_bone), bone_(bone), shift_(shift) {}
  std::string name() const override { return "moved"; }
  std::vector<VertexMatch> match(const CorrespondenceInput& in) override {
    std::vector<VertexMatch> m = ids_.match(in);
    for (VertexMatch& x : m) {
      if (bone_ >= 0 && vertex_bone_[x.vertex] == bone_) x.pixel += shift_;
      if (bone_ >= 0) continue;
      std::mt19937 rng(static_cast<unsigned>(x.vertex));
      std::uniform_real_distribution<double> u(0, in.render->width);
      x.pixel = random_vec2(u, rng);
    }
    return m;
  }

 private:
  IdsCorrespondence ids_;
  const std::vector<int>& vertex_bone_;
  int bone_;
  Vec2 shift_;
};

PipelineResult run(Fixture& f, Correspondence& corr, const PipelineOptions& o) {
  const std::string prompt = "a dog lowering its head to graze";
  ClipProposalSource clip(f.rig, f.scene, f.job.sdf, f.job.placement, prompt);
  PipelineServices svc{&clip, &corr, nullptr, nullptr, {}, {}};
  return run_pipeline(f.job, prompt, svc, o);
}

double joint_distance(const PipelineResult& a, const PipelineResult& b) {
  double d = 0;
  for (std::size_t i = 0; i < a.parameters.A.size(); ++i)
    d += (a.parameters.A[i] - b.parameters.A[i]).norm();
  return d + 10 * (a.parameters.T.translation - b.parameters.T.translation).norm();
}

}  // namespace

TEST(BoneTrim, TakesOutOnlyTheBoneFarAboveItsView) {
  FitView v;
  for (int b = 0; b < 6; ++b) v.clusters.push_back({b, {b}, Vec2::Zero()});
  BoneTrimOptions o;
  o.factor = 3;
  o.min_residual = 10;
  const BoneTrimResult r = trim_bones({v, v}, {{2, 3, 2, 4, 90, 3}, {2, 3, 2, 4, 9, 3}}, o);
  EXPECT_EQ(r.trimmed, 1);
  ASSERT_EQ(r.views[0].clusters.size(), 5u);
  for (const BoneCluster& c : r.views[0].clusters) EXPECT_NE(c.bone, 4);
  // 9 px is more than 3 medians but below min_residual: kept.
  EXPECT_EQ(r.views[1].clusters.size(), 6u);
  EXPECT_NE(r.note.find("view 0 bone 4 (90 px)"), std::string::npos) << r.note;
  // Off (the paper) and uniform residuals (a pose still far from exact targets) trim nothing.
  EXPECT_EQ(trim_bones({v}, {{2, 3, 2, 4, 90, 3}}, {}).trimmed, 0);
  EXPECT_EQ(trim_bones({v}, {{60, 80, 70, 90, 75, 65}}, o).trimmed, 0);
  // min_bones keeps the best-explained ones.
  o.min_bones = 5;
  const BoneTrimResult few = trim_bones({v}, {{2, 3, 2, 80, 90, 3}}, o);
  EXPECT_EQ(few.trimmed, 1);
  EXPECT_EQ(few.views[0].clusters.size(), 5u);
  for (const BoneCluster& c : few.views[0].clusters) EXPECT_NE(c.bone, 4);
  EXPECT_THROW(trim_bones({v}, {{1, 2}}, o), InvalidInput);
  EXPECT_THROW(trim_bones({v, v}, {{1, 2, 3, 4, 5, 6}}, o), InvalidInput);
}

TEST(PipelineGuard, OneBoneMatchedFarOffIsTrimmedAndTheFitComesBack) {
  Fixture f;
  IdsCorrespondence ids;
  const PipelineResult clean = run(f, ids, f.options);
  const int bone = f.small_bone();
  ASSERT_GE(bone, 0);
  MovedMatches moved(f.vertex_bone, bone, Vec2(35, -30));  // 128 px views
  const PipelineResult plain = run(f, moved, f.options);
  EXPECT_FALSE(plain.stages[0].contains("trimmed"));
  PipelineOptions o = f.options;
  o.trim.factor = 3;
  const PipelineResult trimmed = run(f, moved, o);
  ASSERT_TRUE(trimmed.stages[0].contains("trimmed"));
  EXPECT_NE(trimmed.stages[0]["trimmed"].get<std::string>().find("bone " + std::to_string(bone)),
            std::string::npos)
      << trimmed.stages[0]["trimmed"];
  // Without the moved bone the pose is closer to what exact matches give.
  EXPECT_LT(joint_distance(trimmed, clean), joint_distance(plain, clean));
  // Exact matches trim nothing.
  const PipelineResult exact = run(f, ids, o);
  EXPECT_FALSE(exact.stages[0].contains("trimmed"));
  EXPECT_EQ(joint_distance(exact, clean), 0.0);
}

TEST(PipelineGuard, AStageThatCannotExplainItsViewIsRefused) {
  Fixture f;
  // Every match at a random pixel: every bone's target near the image centre, which no pose
  // of an object that cannot shrink explains; the fit ends far above epsilon (62.5 px^2 at
  // 128 px).
  MovedMatches moved(f.vertex_bone, -1, Vec2::Zero());
  PipelineOptions o = f.options;
  o.stage1.fixed_depth = true;
  o.settle_contact = false;
  const PipelineResult taken = run(f, moved, o);
  EXPECT_FALSE(taken.stages[0].contains("refused"));
  o.refuse_ratio = 2;
  const PipelineResult refused = run(f, moved, o);
  ASSERT_TRUE(refused.stages[0].contains("refused")) << refused.stages[0]["terms"];
  // The pose stays the placed rest pose.
  EXPECT_TRUE(refused.parameters.T.translation.isApprox(f.job.placement.translation, 1e-12));
  for (const Vec3& a : refused.parameters.A) EXPECT_EQ(a.norm(), 0.0);
  EXPECT_GT(taken.stages[0]["terms"]["bc"].get<double>(), 2 * scaled_epsilon(o.stage2, 128));
}
