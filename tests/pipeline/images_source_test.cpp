// `--proposals images DIR` end to end through run_job: the run stops with its views and a
// WAITING.txt naming the files it waits for, the test makes them (renders of the quadruped in
// another pose, as a person would bring from elsewhere), and the rerun with resume goes on,
// matched by the classical extractor, to a pose nearer the one in the images than the rest.
#include <gtest/gtest.h>
#include <unistd.h>

#include <fstream>
#include <optional>
#include <sstream>

#include "a3syn/core/errors.h"
#include "a3syn/core/png_io.h"
#include "a3syn/corr/classical_features.h"
#include "a3syn/examples/example_quadruped.h"
#include "a3syn/examples/example_scene.h"
#include "a3syn/optim/articulation.h"
#include "a3syn/pipeline/feature_correspondence.h"
#include "a3syn/pipeline/images_source.h"
#include "a3syn/pipeline/job.h"
#include "a3syn/pipeline/placement.h"
#include "a3syn/pipeline/view_render.h"
#include "a3syn/rig/clip_sampling.h"
#include "a3syn/rig/posed_mesh.h"
#include "small_options.h"

using namespace a3syn;
namespace fs = std::filesystem;

namespace {

//! Passes requests to the images source and keeps the last one (its cameras).
class Spy : public ProposalSource {
 public:
  explicit Spy(const fs::path& dir) : inner_(dir) {}
  std::string name() const override { return inner_.name(); }
  nlohmann::json settings() const override { return inner_.settings(); }
  std::vector<Proposal> propose(const ProposalRequest& r) override {
    last = r;
    return inner_.propose(r);
  }
  ProposalRequest last;

 private:
  ImagesProposalSource inner_;
};

std::string text(const fs::path& p) {
  std::ifstream f(p);
  std::stringstream s;
  s << f.rdbuf();
  return s.str();
}

double mean_distance(const std::vector<Vec3>& a, const std::vector<Vec3>& b) {
  double s = 0;
  for (std::size_t i = 0; i < a.size(); ++i) s += (a[i] - b[i]).norm();
  return s / a.size();
}

struct Fixture {
  RiggedAsset rig = make_example_quadruped();
  TriangleMesh scene = make_example_scene("meadow");
  PipelineOptions options = test::small_pipeline_options();
  fs::path root = fs::temp_directory_path() / ("a3syn_images_" + std::to_string(::getpid()));
  fs::path images = root / "mine";
  JobRequest req;
  Similarity placement;
  double target_time = 0.35;  //!< graze: the neck a third of the way down
  Fixture() {
    options.stage2.rounds = 1;
    fs::remove_all(root);
    PlacementOptions p;
    p.yaw_deg = 30;
    placement = place_object(posed_mesh(rig, rest_state(rig)).vertices, p);
    req.asset = &rig;
    req.scene = &scene;
    req.placement = placement;
    req.out = root / "out";
    req.key = "images-test";
    req.description.prompt = "a dog lowering its head to graze";
  }
  ~Fixture() { fs::remove_all(root); }
  TriangleMesh target() const {
    Pose pose;
    pose.global = placement;
    return posed_mesh(rig, sample_clip(rig, "graze", target_time), pose);
  }
  JobOutcome run(Spy& spy) {
    FeatureCorrespondence classical(std::make_unique<ClassicalFeatureExtractor>());
    return run_job(req, options, [&](const PreparedScene&, const fs::path&) {
      return PipelineServices{&spy, &classical, nullptr, nullptr, {}, {}};
    });
  }
  //! What the person does: one image per view of the last request, under the awaited names.
  void make_images(const ProposalRequest& r) {
    fs::create_directories(images);
    const Proposal p = render_proposal(target(), &scene, r.views, 0, 1);
    for (std::size_t k = 0; k < r.views.size(); ++k)
      write_png(images / proposal_image_name(r, k), p.images[k]);
  }
};

}  // namespace

TEST(ImagesSource, NamesFollowTheViewFiles) {
  ProposalRequest r;
  r.views.resize(1);
  EXPECT_EQ(view_render_name(r, 0), "views/stage1_render.png");
  EXPECT_EQ(proposal_image_name(r, 0), "stage1_proposal.png");
  r.proposal = 2;
  EXPECT_EQ(proposal_image_name(r, 0), "stage1_proposal_2.png");
  r.stage = 2;
  r.round = 1;
  r.attempt = 0;
  EXPECT_EQ(view_render_name(r, 3), "views/stage2_r2_v3_render.png");
  EXPECT_EQ(proposal_image_name(r, 3), "stage2_r2_v3_proposal.png");
  r.attempt = 1;
  EXPECT_EQ(proposal_image_name(r, 3), "stage2_r2_v3_proposal_a1.png");
}

TEST(ImagesSource, WaitsWritesWhatItWaitsForAndResumes) {
  Fixture f;
  Spy spy(f.images);
  // Stage 1: nothing there yet.
  try {
    f.run(spy);
    FAIL() << "did not wait";
  } catch (const ProposalsPending& e) {
    ASSERT_EQ(e.files().size(), 1u);
    EXPECT_NE(std::string(e.what()).find("WAITING.txt"), std::string::npos) << e.what();
  }
  const fs::path work = f.root / "out.partial";
  EXPECT_TRUE(fs::exists(work / "views" / "stage1_render.png"));
  EXPECT_FALSE(fs::exists(f.req.out));
  const std::string waiting = text(work / "WAITING.txt");
  EXPECT_NE(waiting.find((f.images / "stage1_proposal.png").string()), std::string::npos)
      << waiting;
  EXPECT_NE(waiting.find("views/stage1_render.png"), std::string::npos) << waiting;

  // The rendered view is what the person works from: same size as the awaited image.
  const Image view = read_png(work / "views" / "stage1_render.png");
  EXPECT_EQ(view.width, 128);
  f.make_images(spy.last);
  f.req.resume = true;
  // Stage 1 goes on, then stage 2 waits for its four views.
  try {
    f.run(spy);
    FAIL() << "did not wait for stage 2";
  } catch (const ProposalsPending& e) {
    EXPECT_EQ(e.files().size(), 4u);
    EXPECT_EQ(e.files()[0].view, "views/stage2_r1_v0_render.png");
  }
  EXPECT_TRUE(fs::exists(work / "stages" / "stage1.json"));
  EXPECT_NE(text(work / "WAITING.txt").find("stage2_r1_v3_proposal.png"), std::string::npos);
  // Made; a round whose views all miss epsilon asks again (attempt 1, 2: new names).
  std::optional<JobOutcome> done;
  int waits = 0;
  for (; waits < 3 && !done; ++waits) {
    f.make_images(spy.last);
    try {
      done = f.run(spy);
    } catch (const ProposalsPending& e) {
      EXPECT_NE(std::string(e.what()).find("stage 2 round 1"), std::string::npos) << e.what();
      EXPECT_NE(e.files()[0].proposal.string().find("_a" + std::to_string(waits + 1)),
                std::string::npos);
    }
  }
  ASSERT_TRUE(done) << "still waiting after " << waits << " stage-2 attempts";
  const JobOutcome& out = *done;
  std::printf("stage 2 took %d attempt(s): %s\n", waits,
              out.result.stages.back()["attempts"].dump().c_str());
  EXPECT_EQ(out.resumed_stages, 1);
  EXPECT_TRUE(fs::exists(f.req.out / "result.json"));
  EXPECT_FALSE(fs::exists(f.req.out / "WAITING.txt"));
  EXPECT_FALSE(fs::exists(work));

  // The solved pose moved toward the pose in the images.
  Pose rest_pose;
  rest_pose.global = f.placement;
  const TriangleMesh rest = posed_mesh(f.rig, rest_state(f.rig), rest_pose);
  Articulation model(f.rig, rest_state(f.rig));
  ChainState st;
  chain_forward_matrices(model, out.result.parameters, st);
  chain_forward_vertices(model, st);
  const TriangleMesh goal = f.target();
  const double before = mean_distance(rest.vertices, goal.vertices);
  const double after = mean_distance(st.y, goal.vertices);
  std::printf("mean vertex distance to the images' pose: rest %.4f, solved %.4f\n", before, after);
  EXPECT_LT(after, 0.8 * before);
}

TEST(ImagesSource, ResumeWithoutAnInterruptedRunIsBadInput) {
  Fixture f;
  Spy spy(f.images);
  f.req.resume = true;
  EXPECT_THROW(f.run(spy), InvalidInput);
}

TEST(ImagesSource, AnImageOfAnotherSizeIsBadInput) {
  Fixture f;
  Spy spy(f.images);
  EXPECT_THROW(f.run(spy), ProposalsPending);
  fs::create_directories(f.images);
  write_png(f.images / "stage1_proposal.png", Image(64, 64, 3, 90));
  try {
    f.run(spy);
    FAIL() << "no error";
  } catch (const InvalidInput& e) {
    EXPECT_NE(std::string(e.what()).find("64x64"), std::string::npos) << e.what();
  }
}
