// Record/replay: answers stored under the cache directory replay byte for byte without a
// server; a server that dies mid-run leaves the answered requests to replay on the next run.
#include <gtest/gtest.h>

#include <cstdlib>
#include <fstream>
#include <sstream>

#include "a3syn/backends/backend_factory.h"
#include "a3syn/backends/request_cache.h"
#include "a3syn/core/errors.h"
#include "fake_servers.h"

namespace a3syn {
namespace {

namespace fs = std::filesystem;

struct TempDir {
  fs::path path;
  TempDir() {
    static int n = 0;
    path = fs::temp_directory_path() /
           ("a3syn_cache_test_" + std::to_string(::getpid()) + "_" + std::to_string(n++));
    fs::remove_all(path);
  }
  ~TempDir() { fs::remove_all(path); }
};

BackendConfig config_for(const std::string& comfy, const std::string& sd, const std::string& chat) {
  BackendConfig c;
  c.comfyui_url = comfy;
  c.sdapi_url = sd;
  c.verifier_url = chat;
  c.verifier_key_env = "A3SYN_TEST_CACHE_KEY";
  c.timeout_s = 2;
  c.connect_timeout_s = 0.5;
  c.retries = 0;
  return c;
}

struct RunResult {
  std::vector<std::vector<Image>> images;
  std::vector<Verdict> verdicts;
};

//! What a pipeline does: stage-1 proposals, verification, three stage-2 rounds.
RunResult run(Inpainter& comfy, Inpainter& sd, Verifier& verifier) {
  RunResult out;
  out.images.push_back(comfy.inpaint(test::make_request(24, 16, 1, 1.0, 7, 2)));
  out.images.push_back(sd.inpaint(test::make_request(24, 16, 1, 1.0, 9, 1)));
  for (const Image& image : out.images[0]) out.verdicts.push_back(verifier.verify(image, "a dog"));
  const double gammas[3] = {0.8, 0.7, 0.6};
  for (int round = 0; round < 3; ++round) {
    InpaintRequest r = test::make_request(32, 32, 2, gammas[round], 50 + round);
    r.round = round;
    out.images.push_back(comfy.inpaint(r));
  }
  return out;
}

std::string all_text(const fs::path& dir) {
  std::string text;
  for (const auto& e : fs::recursive_directory_iterator(dir))
    if (e.is_regular_file()) {
      std::ifstream in(e.path(), std::ios::binary);
      std::stringstream s;
      s << in.rdbuf();
      text += s.str();
    }
  return text;
}

TEST(RequestCache, ReplayWithTheServersStoppedIsByteIdentical) {
  TempDir cache;
  ::setenv("A3SYN_TEST_CACHE_KEY", "sk-never-stored-42", 1);
  RunResult first;
  std::string comfy_url, sd_url, chat_url;
  {
    test::FakeComfyUi comfy;
    test::FakeSdApi sd;
    test::FakeChat chat;
    chat.content = "{\"is_valid\": false, \"reason\": \"floating\"}";
    comfy_url = comfy.url();
    sd_url = sd.url();
    chat_url = chat.url();
    const BackendConfig c = config_for(comfy_url, sd_url, chat_url);
    auto ci = with_cache(make_inpainter("comfyui", c), cache.path);
    auto si = with_cache(make_inpainter("sdapi", c), cache.path);
    auto v = with_cache(make_verifier("openai", c), cache.path);
    first = run(*ci, *si, *v);
    EXPECT_EQ(comfy.http.requests_to("/prompt").size(), 5u);
  }  // every server stops here
  const BackendConfig c = config_for(comfy_url, sd_url, chat_url);
  auto ci = with_cache(make_inpainter("comfyui", c), cache.path);
  auto si = with_cache(make_inpainter("sdapi", c), cache.path);
  auto v = with_cache(make_verifier("openai", c), cache.path);
  const RunResult second = run(*ci, *si, *v);
  ASSERT_EQ(second.images.size(), first.images.size());
  for (std::size_t i = 0; i < first.images.size(); ++i) {
    ASSERT_EQ(second.images[i].size(), first.images[i].size());
    for (std::size_t k = 0; k < first.images[i].size(); ++k) {
      EXPECT_EQ(second.images[i][k].width, first.images[i][k].width);
      EXPECT_EQ(second.images[i][k].channels, first.images[i][k].channels);
      EXPECT_EQ(second.images[i][k].data, first.images[i][k].data);
    }
  }
  ASSERT_EQ(second.verdicts.size(), 2u);
  for (std::size_t i = 0; i < 2; ++i) {
    EXPECT_FALSE(second.verdicts[i].valid);
    EXPECT_EQ(second.verdicts[i].reason, first.verdicts[i].reason);
  }
  // Without the cache the stopped servers are really gone.
  EXPECT_THROW(make_inpainter("comfyui", c)->inpaint(test::make_request(24, 16, 1, 1.0, 7, 2)),
               BackendError);
  EXPECT_EQ(all_text(cache.path).find("sk-never-stored-42"), std::string::npos);
  ::unsetenv("A3SYN_TEST_CACHE_KEY");
}

TEST(RequestCache, AServerThatDiesMidRunLeavesTheAnsweredRequestsToReplay) {
  TempDir cache;
  auto server = std::make_unique<test::FakeComfyUi>();
  const int port = server->http.port();
  const BackendConfig c = config_for(server->url(), "", "");
  const double gammas[3] = {0.8, 0.7, 0.6};
  auto request = [&](int round) {
    InpaintRequest r = test::make_request(32, 32, 2, gammas[round], 50 + round);
    r.round = round;
    return r;
  };
  std::vector<Image> answered;
  {
    auto inpainter = with_cache(make_inpainter("comfyui", c), cache.path);
    answered.push_back(inpainter->inpaint(request(0)).at(0));
    answered.push_back(inpainter->inpaint(request(1)).at(0));
    server.reset();  // the server dies before round 2
    EXPECT_THROW(inpainter->inpaint(request(2)), BackendError);
  }
  // The next run: rounds 0 and 1 replay, only round 2 reaches the restarted server.
  server = std::make_unique<test::FakeComfyUi>(port);
  auto inpainter = with_cache(make_inpainter("comfyui", c), cache.path);
  EXPECT_EQ(inpainter->inpaint(request(0)).at(0).data, answered[0].data);
  EXPECT_EQ(inpainter->inpaint(request(1)).at(0).data, answered[1].data);
  const InpaintRequest last = request(2);
  EXPECT_EQ(inpainter->inpaint(last).at(0).data,
            test::painted(last.image, last.mask, 52, 0.6).data);
  ASSERT_EQ(server->http.requests_to("/prompt").size(), 1u);
  EXPECT_DOUBLE_EQ(
      test::FakeComfyUi::node(server->graph(0), "KSampler")["inputs"]["denoise"].get<double>(),
      0.6);
}

TEST(RequestCache, KeysChangeWithEveryFieldThatChangesTheAnswer) {
  const InpaintRequest base = test::make_request();
  const std::string k = inpaint_cache_key("b", base);
  auto differs = [&](auto change) {
    InpaintRequest r = base;
    change(r);
    return inpaint_cache_key("b", r) != k;
  };
  EXPECT_NE(inpaint_cache_key("other backend", base), k);
  EXPECT_TRUE(differs([](InpaintRequest& r) { r.seed += 1; }));
  EXPECT_TRUE(differs([](InpaintRequest& r) { r.denoise = 0.8; }));
  EXPECT_TRUE(differs([](InpaintRequest& r) { r.count = 2; }));
  EXPECT_TRUE(differs([](InpaintRequest& r) { r.prompt += "!"; }));
  EXPECT_TRUE(differs([](InpaintRequest& r) { r.stage = 2; }));
  EXPECT_TRUE(differs([](InpaintRequest& r) { r.image.data[5] ^= 1; }));
  EXPECT_TRUE(differs([](InpaintRequest& r) { r.mask.data[0] ^= 255; }));
  EXPECT_FALSE(differs([](InpaintRequest& r) { r.round = 2; }));
  EXPECT_NE(verify_cache_key("b", base.image, "p"), verify_cache_key("b", base.image, "q"));
}

TEST(RequestCache, FailuresAreNotStoredAndCorruptEntriesSayWhichFile) {
  TempDir cache;
  const BackendConfig c =
      config_for("http://127.0.0.1:" + std::to_string(test::closed_port()), "", "");
  auto inpainter = with_cache(make_inpainter("comfyui", c), cache.path);
  EXPECT_THROW(inpainter->inpaint(test::make_request()), BackendError);
  EXPECT_FALSE(fs::exists(cache.path / "inpaint") && !fs::is_empty(cache.path / "inpaint"));

  const InpaintRequest r = test::make_request();
  const fs::path entry =
      cache.path / "inpaint" / (inpaint_cache_key(inpainter->describe(), r) + ".json");
  fs::create_directories(entry.parent_path());
  std::ofstream(entry) << "{\"format\": \"a3syn-backend-cache/1\", \"images\": [\"!!\"]}";
  try {
    inpainter->inpaint(r);
    FAIL();
  } catch (const InvalidInput& e) {
    EXPECT_NE(std::string(e.what()).find(entry.string()), std::string::npos);
  }
  // A format that is no string is the same bad entry (j.value("format", "") threw nlohmann's
  // type_error out of the cache).
  std::ofstream(entry) << "{\"format\": [1], \"images\": []}";
  try {
    inpainter->inpaint(r);
    FAIL();
  } catch (const InvalidInput& e) {
    EXPECT_NE(std::string(e.what()).find("not an a3syn backend cache entry"), std::string::npos);
  }
}

}  // namespace
}  // namespace a3syn
