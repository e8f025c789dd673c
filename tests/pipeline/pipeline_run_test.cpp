// The whole pipeline on the built-in quadruped with small images: clip proposals and exact
// correspondences reach contact without collision, a verifier that rejects everything stops
// at the limit, an interrupted run resumes from its last finished stage to the same result.
#include <gtest/gtest.h>

#include <algorithm>
#include <limits>
#include <map>

#include "a3syn/core/errors.h"
#include "a3syn/examples/example_quadruped.h"
#include "a3syn/examples/example_scene.h"
#include "a3syn/pipeline/clip_source.h"
#include "a3syn/pipeline/inpainter_source.h"
#include "a3syn/pipeline/pipeline.h"
#include "a3syn/pipeline/placement.h"
#include "a3syn/rig/posed_mesh.h"
#include "small_options.h"
#include "support/sanitized.h"

using namespace a3syn;
using a3syn::test::small_pipeline_options;

namespace {

struct Fixture {
  RiggedAsset rig = make_example_quadruped();
  TriangleMesh scene = make_example_scene("meadow");
  PipelineOptions options = small_pipeline_options();
  PreparedScene job;
  Fixture() {
    PlacementOptions p;
    p.yaw_deg = 30;
    job = prepare_scene(rig, scene, place_object(posed_mesh(rig, rest_state(rig)).vertices, p),
                        options);
  }
};

class MemoryStore : public StageStore {
 public:
  std::map<std::string, nlohmann::json> saved;
  int images = 0;
  std::optional<nlohmann::json> load(const std::string& name) override {
    const auto it = saved.find(name);
    if (it == saved.end()) return std::nullopt;
    return it->second;
  }
  void save(const std::string& name, const nlohmann::json& r) override { saved[name] = r; }
  void write_image(const std::string&, const Image&) override { ++images; }
};

class RejectAll : public Verifier {
 public:
  int calls = 0;
  std::string describe() const override { return "reject-all"; }
  Verdict verify(const Image&, const std::string&) override {
    ++calls;
    return {false, "never"};
  }
};

//! Passes every call to inner; the proxies below change one.
class ForwardingSource : public ProposalSource {
 public:
  explicit ForwardingSource(ProposalSource& inner) : inner_(inner) {}
  std::string name() const override { return inner_.name(); }
  nlohmann::json settings() const override { return inner_.settings(); }
  std::vector<Proposal> propose(const ProposalRequest& r) override { return inner_.propose(r); }
  void accept(const nlohmann::json& info) override { inner_.accept(info); }
  bool makes_more() const override { return inner_.makes_more(); }

 private:
  ProposalSource& inner_;
};

//! Fails from the n-th stage-2 call on, like a server that dies mid-run.
class DyingSource : public ForwardingSource {
 public:
  DyingSource(ProposalSource& inner, int stage2_calls)
      : ForwardingSource(inner), left_(stage2_calls) {}
  std::vector<Proposal> propose(const ProposalRequest& r) override {
    if (r.stage == 2 && left_-- <= 0) throw BackendError("http://loopback", 500, "server died");
    return ForwardingSource::propose(r);
  }

 private:
  int left_;
};

//! Stage 1's first proposal with its vertex pixels reversed among the visible vertices, so
//! its exact matches put every bone on another bone's pixels; counts the stage-1 requests.
//! more: what makes_more answers.
class ScrambledFirst : public ForwardingSource {
 public:
  ScrambledFirst(ProposalSource& inner, bool more) : ForwardingSource(inner), more_(more) {}
  std::vector<Proposal> propose(const ProposalRequest& r) override {
    std::vector<Proposal> out = ForwardingSource::propose(r);
    if (r.stage != 1) return out;
    ++stage1_requests;
    if (r.proposal != 0) return out;
    VertexPixels& v = out.at(0).vertices.at(0);
    std::vector<Vec2> seen;
    for (std::size_t i = 0; i < v.pixel.size(); ++i)
      if (v.visible[i]) seen.push_back(v.pixel[i]);
    std::reverse(seen.begin(), seen.end());
    for (std::size_t i = 0, k = 0; i < v.pixel.size(); ++i)
      if (v.visible[i]) v.pixel[i] = seen[k++];
    return out;
  }
  bool makes_more() const override { return more_; }
  int stage1_requests = 0;

 private:
  bool more_;
};

}  // namespace

TEST(PipelineRun, Stage1CandidatesKeepTheFitThatExplainsItsTargetsBest) {
  Fixture f;
  f.options.stage2.rounds = 0;
  const std::string prompt = "a dog walking";
  ClipProposalSource clip(f.rig, f.scene, f.job.sdf, f.job.placement, prompt);
  IdsCorrespondence ids;
  // One candidate (the paper): the scrambled first proposal is the one fitted.
  ScrambledFirst one(clip, true);
  const PipelineResult paper =
      run_pipeline(f.job, prompt, {&one, &ids, nullptr, nullptr, {}, {}}, f.options);
  const nlohmann::json& p1 = paper.stages.at(0);
  EXPECT_EQ(p1["proposal"]["seed"], 0);
  EXPECT_FALSE(p1.contains("candidates"));
  EXPECT_EQ(one.stage1_requests, 1);
  // Three: each fitted from the rest pose; the scrambled one ends far higher and loses.
  f.options.stage1.candidates = 3;
  ScrambledFirst three(clip, true);
  const PipelineResult r =
      run_pipeline(f.job, prompt, {&three, &ids, nullptr, nullptr, {}, {}}, f.options);
  const nlohmann::json& s1 = r.stages.at(0);
  EXPECT_EQ(three.stage1_requests, 3);
  ASSERT_EQ(s1["candidates"].size(), 3u);
  const std::size_t kept = s1["candidate_kept"].get<std::size_t>();
  EXPECT_NE(kept, 0u);
  double lowest = std::numeric_limits<double>::infinity();
  for (const nlohmann::json& c : s1["candidates"]) lowest = std::min(lowest, c["bc"].get<double>());
  EXPECT_EQ(s1["candidates"][kept]["bc"].get<double>(), lowest);
  EXPECT_GT(s1["candidates"][0]["bc"].get<double>(), 4 * lowest);
  EXPECT_EQ(s1["terms"]["bc"].get<double>(), lowest);
  EXPECT_EQ(s1["proposal"]["seed"], s1["candidates"][kept]["seed"]);
  EXPECT_EQ(s1["proposals"].size(), 3u);
  // The kept candidate's fit alone is in the run's log: it starts at step 0.
  ASSERT_FALSE(r.log.empty());
  EXPECT_EQ(r.log.front().step, 0);
  EXPECT_EQ(r.log.size(), paper.log.size());
  EXPECT_EQ(r.log.back().terms.bc, lowest);
  // A source whose images a person makes is asked for one.
  ScrambledFirst person(clip, false);
  const PipelineResult by_hand =
      run_pipeline(f.job, prompt, {&person, &ids, nullptr, nullptr, {}, {}}, f.options);
  EXPECT_EQ(person.stage1_requests, 1);
  EXPECT_FALSE(by_hand.stages.at(0).contains("candidates"));
}

TEST(PipelineRun, ClipProposalsReachContactWithoutCollision) {
  Fixture f;
  const std::string prompt = "a dog lowering its head to graze";
  ClipProposalSource clip(f.rig, f.scene, f.job.sdf, f.job.placement, prompt);
  IdsCorrespondence ids;
  MemoryStore store;
  std::vector<std::string> lines;
  PipelineServices svc{
      &clip, &ids, nullptr, &store, [&](int, const std::string& l) { lines.push_back(l); }, {}};
  const PipelineResult r = run_pipeline(f.job, prompt, svc, f.options);
  EXPECT_EQ(r.proposal.value("clip", ""), "graze");
  ASSERT_EQ(r.stages.size(), 4u);
  EXPECT_EQ(store.saved.size(), 4u);
  EXPECT_GT(store.images, 10);
  EXPECT_GE(r.metrics.non_collision, 0.99);
  EXPECT_EQ(r.metrics.contact, 1.0);
  // Stage 1 pulls the bones onto the proposal: the fit lowers L_BC a lot.
  const nlohmann::json& log1 = r.stages[0]["log"];
  EXPECT_LT(log1.back()["terms"]["bc"].get<double>(),
            0.2 * log1.front()["terms"]["bc"].get<double>());
  // One progress line per stage and round at least.
  int stage_lines = 0;
  for (const std::string& l : lines) stage_lines += l.rfind("stage", 0) == 0;
  EXPECT_GE(stage_lines, 4);
  // The log continues across stages.
  for (std::size_t i = 1; i < r.log.size(); ++i) EXPECT_GE(r.log[i].step, r.log[i - 1].step);
}

TEST(PipelineRun, VerifierThatRejectsEverythingStopsAtTheLimit) {
  Fixture f;
  f.options.stage1.max_attempts = 2;
  f.options.stage1.proposals = 3;
  ClipProposalSource clip(f.rig, f.scene, f.job.sdf, f.job.placement, "a dog walking");
  IdsCorrespondence ids;
  RejectAll no;
  PipelineServices svc{&clip, &ids, &no, nullptr, {}, {}};
  try {
    run_pipeline(f.job, "a dog walking", svc, f.options);
    FAIL() << "no error";
  } catch (const SolverError& e) {
    EXPECT_NE(std::string(e.what()).find("6 proposals over 2 attempts"), std::string::npos)
        << e.what();
  }
  EXPECT_EQ(no.calls, 6);
}

TEST(PipelineRun, InterruptedRunResumesToTheSameResult) {
  Fixture f;
  f.options.stage2.rounds = 2;
  if (test::kSanitized) {
    // Three runs (whole, dying, resumed) took 178 s under ASan (load 6-22); what is checked,
    // that the resumed run equals the whole one stage by stage, needs stages, not steps.
    f.options.stage1.steps = 50;
    f.options.stage2.steps = 25;
  }
  const std::string prompt = "a dog walking";
  IdsCorrespondence ids;
  ClipProposalSource clean(f.rig, f.scene, f.job.sdf, f.job.placement, prompt);
  const PipelineResult whole =
      run_pipeline(f.job, prompt, {&clean, &ids, nullptr, nullptr, {}, {}}, f.options);

  ClipProposalSource clip(f.rig, f.scene, f.job.sdf, f.job.placement, prompt);
  DyingSource dying(clip, 1);
  MemoryStore store;
  EXPECT_THROW(run_pipeline(f.job, prompt, {&dying, &ids, nullptr, &store, {}, {}}, f.options),
               BackendError);
  EXPECT_EQ(store.saved.count("stage1"), 1u);
  EXPECT_EQ(store.saved.count("stage2_round1"), 1u);
  EXPECT_EQ(store.saved.count("stage2_round2"), 0u);

  ClipProposalSource fresh(f.rig, f.scene, f.job.sdf, f.job.placement, prompt);
  std::vector<std::string> lines;
  const PipelineResult resumed = run_pipeline(
      f.job, prompt,
      {&fresh, &ids, nullptr, &store, [&](int, const std::string& l) { lines.push_back(l); }, {}},
      f.options);
  int resumed_lines = 0;
  for (const std::string& l : lines) resumed_lines += l.find("resumed") != std::string::npos;
  EXPECT_EQ(resumed_lines, 2);
  ASSERT_EQ(resumed.parameters.A.size(), whole.parameters.A.size());
  for (std::size_t b = 0; b < whole.parameters.A.size(); ++b)
    EXPECT_LT((resumed.parameters.A[b] - whole.parameters.A[b]).norm(), 1e-6) << "bone " << b;
  EXPECT_LT((resumed.parameters.T.translation - whole.parameters.T.translation).norm(), 1e-6);
}

TEST(PipelineRun, IdsNeedsARenderingSource) {
  Fixture f;
  class Grey : public Inpainter {
   public:
    std::string describe() const override { return "grey"; }
    std::vector<Image> inpaint(const InpaintRequest& r) override {
      return {Image(r.image.width, r.image.height, 3, 128)};
    }
  } grey;
  InpainterProposalSource src(grey);
  IdsCorrespondence ids;
  try {
    run_pipeline(f.job, "a dog", {&src, &ids, nullptr, nullptr, {}, {}}, f.options);
    FAIL() << "no error";
  } catch (const InvalidInput& e) {
    EXPECT_NE(std::string(e.what()).find("renders the object itself"), std::string::npos)
        << e.what();
  }
}

TEST(PipelineRun, ClipRetryOfTheSameViewsGivesTheSameRenderWithItsOwnSeed) {
  // Stage-2 retries ask the clip source for the accepted candidate in the same views: the
  // render is reused, so it must equal a fresh source's render; other views are drawn anew.
  Fixture f;
  ClipProposalSource clip(f.rig, f.scene, f.job.sdf, f.job.placement, "a dog grazing");
  ClipProposalSource fresh(f.rig, f.scene, f.job.sdf, f.job.placement, "a dog grazing");
  Camera a = camera_from_fov(64, 64, 40), b = a;
  look_at(a, f.job.placement.translation + Vec3(2, 1, 2), f.job.placement.translation);
  look_at(b, f.job.placement.translation + Vec3(-2, 1, 2), f.job.placement.translation);
  ProposalRequest r{2, 0, 0, {{a, {}, {}}}, "a dog grazing", 0.8, {7}};
  const Proposal first = clip.propose(r).at(0);
  r.attempt = 1;
  r.seeds = {8};
  const Proposal again = clip.propose(r).at(0);
  EXPECT_EQ(first.seed, 7u);
  EXPECT_EQ(again.seed, 8u);
  EXPECT_EQ(again.images.at(0).data, fresh.propose(r).at(0).images.at(0).data);
  EXPECT_EQ(again.vertices.at(0).pixel, first.vertices.at(0).pixel);
  r.views[0].camera = b;
  const Proposal other = clip.propose(r).at(0);
  EXPECT_NE(other.images.at(0).data, first.images.at(0).data);
  EXPECT_EQ(other.images.at(0).data, fresh.propose(r).at(0).images.at(0).data);
}

// Stage1Config/Stage2Config::rematch: the steps in blocks, each after the first matched again
// at the pose reached; the blocks' steps add up to the stage's and each re-match is recorded.
TEST(PipelineRun, RematchBlocksSplitTheStepsAndRecordEachMatch) {
  const std::string prompt = "a dog lowering its head to graze";
  const auto run = [&](int stage1_blocks, int stage2_blocks) {
    Fixture f;
    f.options.stage1.rematch = stage1_blocks;
    f.options.stage2.rematch = stage2_blocks;
    f.options.stage2.rounds = 1;
    f.options.stage2.epsilon = 1e6;  // every view passes: the round fits whatever it matched
    ClipProposalSource clip(f.rig, f.scene, f.job.sdf, f.job.placement, prompt);
    IdsCorrespondence ids;
    PipelineServices svc{&clip, &ids, nullptr, nullptr, {}, {}};
    return std::make_pair(run_pipeline(f.job, prompt, svc, f.options), f.options);
  };
  const auto [r1, o1] = run(3, 1);
  const nlohmann::json& s1 = r1.stages.at(0);
  ASSERT_TRUE(s1.contains("rematch")) << s1.dump();
  ASSERT_EQ(s1["rematch"].size(), 2u);
  for (int b = 0; b < 2; ++b) {
    EXPECT_EQ(s1["rematch"][b]["block"].get<int>(), b + 1);
    EXPECT_GT(s1["rematch"][b]["bones"].get<int>(), 0);
  }
  // No block refused, so the record holds the three blocks' steps, numbered through (each
  // block logs its start and every step: a block's start is the step the previous one ended on).
  EXPECT_FALSE(s1.contains("refused_block"));
  EXPECT_EQ(s1["steps_done"].get<int>(), o1.stage1.steps);
  ASSERT_EQ(s1["log"].size(), static_cast<std::size_t>(o1.stage1.steps + 3));
  for (std::size_t i = 1; i < s1["log"].size(); ++i)
    EXPECT_GE(s1["log"][i]["step"].get<int>(), s1["log"][i - 1]["step"].get<int>());
  EXPECT_EQ(s1["log"].back()["step"].get<int>(), o1.stage1.steps);
  EXPECT_FALSE(r1.stages.at(1).contains("rematch"));

  const auto [r2, o2] = run(1, 3);
  EXPECT_FALSE(r2.stages.at(0).contains("rematch"));
  const nlohmann::json& s2 = r2.stages.at(1);
  ASSERT_EQ(s2.value("status", ""), "ok") << s2.dump();
  ASSERT_TRUE(s2.contains("rematch")) << s2.dump();
  ASSERT_EQ(s2["rematch"].size(), 2u);
  EXPECT_EQ(s2["rematch"][1]["block"].get<int>(), 2);
  EXPECT_EQ(s2["rematch"][1]["views"].size(), static_cast<std::size_t>(o2.stage2.views));
  EXPECT_EQ(s2["steps_done"].get<int>(), o2.stage2.steps);
  EXPECT_GE(r2.metrics.non_collision, 0.99);
}

//! Exact matches that note, per call, whether the pipeline asked for a re-match.
class RematchRecorder : public IdsCorrespondence {
 public:
  std::vector<int> rematch;
  std::vector<VertexMatch> match(const CorrespondenceInput& in) override {
    rematch.push_back(in.rematch);
    return IdsCorrespondence::match(in);
  }
};

// CorrespondenceInput::rematch marks the calls whose pose is a fit to the same kind of
// proposal: the re-match blocks of both stages, and with Stage2Config::guided_from_round the
// first match of every stage-2 round from that round on (one call per view).
TEST(PipelineRun, ReMatchesAndLaterStage2RoundsAskForANearMatch) {
  const std::string prompt = "a dog lowering its head to graze";
  const auto run = [&](int guided_from_round, int stage2_blocks = 1) {
    Fixture f;
    f.options.stage1.rematch = 2;
    f.options.stage2.rematch = stage2_blocks;
    f.options.stage2.rounds = 2;
    f.options.stage2.epsilon = 1e6;  // every view passes: one proposal per round
    f.options.stage2.guided_from_round = guided_from_round;
    ClipProposalSource clip(f.rig, f.scene, f.job.sdf, f.job.placement, prompt);
    RematchRecorder rec;
    PipelineServices svc{&clip, &rec, nullptr, nullptr, {}, {}};
    const PipelineResult r = run_pipeline(f.job, prompt, svc, f.options);
    EXPECT_EQ(options_json(f.options)["stage2"]["guided_from_round"].get<int>(), guided_from_round);
    EXPECT_FALSE(r.stages.empty());
    return std::make_pair(rec.rematch, f.options.stage2.views);
  };
  const auto count = [](const std::vector<int>& v) {
    return static_cast<int>(std::count_if(v.begin(), v.end(), [](int k) { return k > 0; }));
  };
  const auto [never, views] = run(0);
  ASSERT_FALSE(never.empty());
  EXPECT_FALSE(never.front());  // stage 1's first match
  EXPECT_EQ(count(never), 1);   // stage 1's second block; stage 2 has no re-match block
  const auto [second, v2] = run(2);
  ASSERT_EQ(second.size(), never.size());
  EXPECT_EQ(count(second), 1 + views);              // round 2's views
  EXPECT_EQ(second.back(), 1);                      // round 2's first match: its first re-match
  EXPECT_EQ(second[second.size() - 1 - views], 0);  // round 1's last view
  const auto [all, v1] = run(1);
  ASSERT_EQ(all.size(), never.size());
  EXPECT_EQ(count(all), 1 + 2 * views);
  // A guided round's re-match blocks count on from its first match: block 1 is re-match 2.
  const auto [blocks, vb] = run(1, 2);
  EXPECT_EQ(blocks.back(), 2);
  EXPECT_EQ(*std::max_element(blocks.begin(), blocks.end()), 2);
}

//! Counts the calls that come with the bones of the vertices and the skeleton.
class BonesRecorder : public IdsCorrespondence {
 public:
  int calls = 0, with_bones = 0;
  std::size_t bones = 0;
  std::vector<VertexMatch> match(const CorrespondenceInput& in) override {
    ++calls;
    if (in.skeleton && in.vertex_bone && in.vertex_bone->size() == in.render_visible->size() &&
        in.skeleton->parent.size() == in.skeleton->joint.size()) {
      ++with_bones;
      bones = in.skeleton->parent.size();
    }
    return IdsCorrespondence::match(in);
  }
};

// Every match call, both stages, gets what the kinematic repair reads
// (FeatureMatchOptions::kinematic_px): each vertex's bone and the skeleton in our render.
TEST(PipelineRun, EveryMatchGetsTheVerticesBonesAndTheSkeleton) {
  Fixture f;
  f.options.stage2.rounds = 1;
  const std::string prompt = "a dog lowering its head to graze";
  ClipProposalSource clip(f.rig, f.scene, f.job.sdf, f.job.placement, prompt);
  BonesRecorder rec;
  PipelineServices svc{&clip, &rec, nullptr, nullptr, {}, {}};
  run_pipeline(f.job, prompt, svc, f.options);
  EXPECT_GT(rec.calls, 1);
  EXPECT_EQ(rec.with_bones, rec.calls);
  EXPECT_GT(rec.bones, 4u);
}

// BoneCorrespondenceOptions::verify: the pipeline hands the bone filter our render's pixels and
// joints; each match's record counts what the checks dropped, the options record them, and the
// joint check alone (without the per-bone maps it compares) is refused.
TEST(PipelineRun, BoneVerificationIsRecordedAndTheJointCheckNeedsIt) {
  const std::string prompt = "a dog lowering its head to graze";
  Fixture f;
  f.options.stage2.rounds = 0;
  f.options.correspondence.verify.joint_px = 25;
  ClipProposalSource clip(f.rig, f.scene, f.job.sdf, f.job.placement, prompt);
  IdsCorrespondence ids;
  PipelineServices svc{&clip, &ids, nullptr, nullptr, {}, {}};
  EXPECT_THROW(run_pipeline(f.job, prompt, svc, f.options), InvalidInput);
  f.options.correspondence.verify.inlier_px = 10;
  const PipelineResult r = run_pipeline(f.job, prompt, svc, f.options);
  const nlohmann::json& t = r.stages.at(0).at("proposal");
  ASSERT_TRUE(t.contains("dropped_geometry")) << t.dump();
  ASSERT_TRUE(t.contains("dropped_joints")) << t.dump();
  EXPECT_GT(t["bones"].get<int>(), 0);
  const nlohmann::json o = options_json(f.options);
  EXPECT_EQ(o["correspondence"]["verify"]["joint_px"].get<double>(), 25.0);
  f.options.correspondence.verify = {};
  EXPECT_FALSE(options_json(f.options)["correspondence"].contains("verify"))
      << "off: the record is as before the option existed";
}
