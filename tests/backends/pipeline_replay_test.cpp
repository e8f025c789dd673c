// Replay at the level of the whole run (issue 10): `a3syn pose`'s job against a loopback
// OpenAI-compatible verifier, then the same job with the server stopped, replaying from the
// shared record/replay cache, gives a byte-identical result.json; the wall times, which
// differ between the runs, are in timings.json.
#include <gtest/gtest.h>

#include <fstream>
#include <sstream>

#include "a3syn/backends/backend_factory.h"
#include "a3syn/core/errors.h"
#include "a3syn/examples/example_quadruped.h"
#include "a3syn/examples/example_scene.h"
#include "a3syn/pipeline/clip_source.h"
#include "a3syn/pipeline/job.h"
#include "a3syn/pipeline/placement.h"
#include "a3syn/rig/posed_mesh.h"
#include "fake_servers.h"

namespace a3syn {
namespace {

namespace fs = std::filesystem;

std::string file_text(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

struct Job {
  RiggedAsset rig = make_example_quadruped();
  TriangleMesh scene = make_example_scene("meadow");
  PipelineOptions options;
  JobRequest request;
  Job() {
    options.image_size = 96;
    options.supersample = 1;
    options.sdf.resolution = 40;
    options.stage1.steps = 60;
    options.stage2.steps = 30;
    PlacementOptions p;
    p.yaw_deg = 30;
    request.asset = &rig;
    request.scene = &scene;
    request.placement = place_object(posed_mesh(rig, rest_state(rig)).vertices, p);
    request.key = "replay-test";
    request.description.object = "example quadruped";
    request.description.scene = "example meadow";
    request.description.prompt = "a dog lowering its head to graze";
  }
  //! One whole run into out, its verifier the loopback chat endpoint at url through cache.
  JobOutcome run(const fs::path& out, const std::string& url, const fs::path& cache) {
    BackendConfig c = test::quick_config();
    c.verifier_url = url;
    std::unique_ptr<ClipProposalSource> clip;
    IdsCorrespondence ids;
    std::unique_ptr<Verifier> verifier;
    request.out = out;
    return run_job(request, options, [&](const PreparedScene& job, const fs::path&) {
      clip = std::make_unique<ClipProposalSource>(rig, scene, job.sdf, job.placement,
                                                  request.description.prompt);
      verifier = with_cache(make_verifier("openai", c), cache);
      return PipelineServices{clip.get(), &ids, verifier.get(),
                              nullptr,    {},   {{"verifier", verifier->describe()}}};
    });
  }
};

struct TempDir {
  fs::path path;
  TempDir() {
    path = fs::temp_directory_path() / ("a3syn_pipeline_replay_" + std::to_string(::getpid()));
    fs::remove_all(path);
    fs::create_directories(path);
  }
  ~TempDir() { fs::remove_all(path); }
};

}  // namespace

TEST(PipelineReplay, TheSameRunWithTheServerStoppedGivesByteIdenticalResultJson) {
  TempDir tmp;
  const fs::path cache = tmp.path / "cache";
  Job job;
  std::string url;
  std::size_t asked = 0;
  {
    test::FakeChat chat;
    url = chat.url();
    job.run(tmp.path / "live", url, cache);
    asked = chat.http.requests_to("/v1/chat/completions").size();
  }  // the server stops here
  EXPECT_GE(asked, 1u);
  job.run(tmp.path / "replayed", url, cache);

  const std::string live = file_text(tmp.path / "live" / "result.json");
  const std::string replayed = file_text(tmp.path / "replayed" / "result.json");
  ASSERT_FALSE(live.empty());
  EXPECT_TRUE(live == replayed) << "result.json differs between the live and the replayed run";
  // The wall times went to timings.json, one per stage at least.
  const nlohmann::json t = nlohmann::json::parse(file_text(tmp.path / "live" / "timings.json"));
  EXPECT_EQ(t.value("format", ""), "a3syn-timings/1");
  EXPECT_TRUE(t["seconds"].contains("stage1"));
  EXPECT_TRUE(t["seconds"].contains("sdf"));
  EXPECT_EQ(live.find("\"seconds"), std::string::npos) << "a wall time is left in result.json";

  // Without the cache the verifier really has no server any more.
  BackendConfig c = test::quick_config();
  c.verifier_url = url;
  EXPECT_THROW(make_verifier("openai", c)->verify(Image(8, 8, 3), "a dog"), BackendError);
}

}  // namespace a3syn
