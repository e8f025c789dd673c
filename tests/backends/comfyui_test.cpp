// ComfyUI protocol (DESIGN.md 6) against a loopback server: the exact uploads, graphs and
// downloads, and each failure as a BackendError that names the endpoint.
#include <gtest/gtest.h>

#include "a3syn/backends/backend_factory.h"
#include "a3syn/backends/comfyui_graph.h"
#include "a3syn/core/errors.h"
#include "a3syn/core/file_io.h"
#include "fake_servers.h"

namespace a3syn {
namespace {

using test::FakeComfyUi;
using test::make_request;

BackendConfig comfy_config(const std::string& url) {
  BackendConfig c = test::quick_config();
  c.comfyui_url = url;
  return c;
}

TEST(ComfyUi, UploadsImageAndMaskQueuesOneGraphPerSeedAndDownloads) {
  FakeComfyUi server;
  auto inpainter = make_inpainter("comfyui", comfy_config(server.url()));
  const InpaintRequest request = make_request(24, 16, 1, 1.0, 7, 2);
  const std::vector<Image> images = inpainter->inpaint(request);

  // Two uploads: the image as RGB PNG and the mask as an opaque black/white PNG, white where
  // the request's mask is 255, both with type=input and overwrite=true.
  const auto uploads = server.http.requests_to("/upload/image");
  ASSERT_EQ(uploads.size(), 2u);
  for (const auto& u : uploads) {
    ASSERT_EQ(u.files.count("image"), 1u);
    EXPECT_EQ(u.files.find("image")->second.content_type, "image/png");
    EXPECT_EQ(u.files.find("type")->second.content, "input");
    EXPECT_EQ(u.files.find("overwrite")->second.content, "true");
  }
  const nlohmann::json graph0 = server.graph(0);
  const std::string image_name = FakeComfyUi::node(graph0, "LoadImage")["inputs"]["image"];
  const std::string mask_name = FakeComfyUi::node(graph0, "LoadImageMask")["inputs"]["image"];
  const Image sent_image = server.upload(image_name);
  EXPECT_EQ(sent_image.channels, 3);
  EXPECT_EQ(sent_image.data, request.image.data);
  const Image sent_mask = server.upload(mask_name);
  ASSERT_EQ(sent_mask.channels, 3);  // opaque: no alpha channel
  for (int y = 0; y < request.mask.height; ++y)
    for (int x = 0; x < request.mask.width; ++x)
      for (int c = 0; c < 3; ++c) ASSERT_EQ(sent_mask.at(x, y, c), request.mask.at(x, y) ? 255 : 0);

  // One /prompt per seed with client_id; the placeholders carry typed values.
  const auto prompts = server.http.requests_to("/prompt");
  ASSERT_EQ(prompts.size(), 2u);
  EXPECT_TRUE(nlohmann::json::parse(prompts[0].body).contains("client_id"));
  for (int i = 0; i < 2; ++i) {
    const nlohmann::json g = server.graph(i);
    const nlohmann::json sampler = FakeComfyUi::node(g, "KSampler")["inputs"];
    EXPECT_EQ(sampler["seed"], 7 + i);
    EXPECT_TRUE(sampler["seed"].is_number_integer());
    EXPECT_EQ(sampler["denoise"], 1.0);
    EXPECT_EQ(FakeComfyUi::node(g, "LoadImageMask")["inputs"]["channel"], "red");
    EXPECT_EQ(FakeComfyUi::node(g, "CLIPTextEncode")["inputs"]["text"], request.prompt);
    // Stage 1 is the Flux ControlNet-inpainting graph.
    EXPECT_NO_THROW(FakeComfyUi::node(g, "ControlNetInpaintingAliMamaApply"));
  }
  // Polled the history until done, then fetched each image from /view.
  EXPECT_GE(server.http.requests_to("/history/", true).size(), 4u);
  const auto views = server.http.requests_to("/view");
  ASSERT_EQ(views.size(), 2u);
  EXPECT_EQ(views[0].params.find("type")->second, "output");

  ASSERT_EQ(images.size(), 2u);
  for (int i = 0; i < 2; ++i) {
    EXPECT_EQ(images[i].width, 24);
    EXPECT_EQ(images[i].height, 16);
    EXPECT_EQ(images[i].channels, 3);
    EXPECT_EQ(images[i].data, test::painted(request.image, request.mask, 7 + i, 1.0).data);
  }
}

TEST(ComfyUi, StageTwoUsesThePartialDenoiseGraphWithEachRoundsDenoise) {
  FakeComfyUi server;
  auto inpainter = make_inpainter("comfyui", comfy_config(server.url()));
  const double gammas[3] = {0.8, 0.7, 0.6};
  for (int round = 0; round < 3; ++round) {
    InpaintRequest r = make_request(32, 32, 2, gammas[round], 100 + round);
    r.round = round;
    const std::vector<Image> out = inpainter->inpaint(r);
    ASSERT_EQ(out.size(), 1u);
    EXPECT_EQ(out[0].data, test::painted(r.image, r.mask, 100 + round, gammas[round]).data);
  }
  for (int round = 0; round < 3; ++round) {
    const nlohmann::json g = server.graph(round);
    EXPECT_DOUBLE_EQ(FakeComfyUi::node(g, "KSampler")["inputs"]["denoise"].get<double>(),
                     gammas[round]);
    EXPECT_EQ(FakeComfyUi::node(g, "KSampler")["inputs"]["seed"], 100 + round);
    EXPECT_NO_THROW(FakeComfyUi::node(g, "VAEEncode"));
    EXPECT_NO_THROW(FakeComfyUi::node(g, "SetLatentNoiseMask"));
    EXPECT_THROW(FakeComfyUi::node(g, "ControlNetInpaintingAliMamaApply"), std::runtime_error);
  }
}

TEST(ComfyUi, UserGraphPlaceholdersAreFilledTypedOrAsText) {
  FakeComfyUi server;
  const auto dir =
      std::filesystem::temp_directory_path() / ("a3syn_graph_" + std::to_string(::getpid()));
  const auto file = dir / "mine.json";
  write_file_atomic(file, std::string(R"({
    "1": {"class_type": "LoadImage", "inputs": {"image": "{{image}}"}},
    "2": {"class_type": "LoadImageMask", "inputs": {"image": "{{mask}}", "channel": "red"}},
    "3": {"class_type": "EmptyLatentImage", "inputs": {"width": "{{width}}", "height": "{{height}}", "batch_size": 1}},
    "4": {"class_type": "CLIPTextEncode", "inputs": {"text": "a photo of {{prompt}}, seed {{seed}}"}},
    "5": {"class_type": "KSampler", "inputs": {"seed": "{{seed}}", "denoise": "{{denoise}}"}},
    "6": {"class_type": "SaveImage", "inputs": {"images": ["5", 0]}}
  })"));
  BackendConfig c = comfy_config(server.url());
  c.comfyui_graph_stage1 = file;
  auto inpainter = make_inpainter("comfyui", c);
  EXPECT_NE(inpainter->describe().find(file.string()), std::string::npos);
  inpainter->inpaint(make_request(20, 12, 1, 1.0, 5));
  const nlohmann::json g = server.graph(0);
  EXPECT_EQ(g["3"]["inputs"]["width"], 20);
  EXPECT_TRUE(g["3"]["inputs"]["width"].is_number_integer());
  EXPECT_EQ(g["3"]["inputs"]["height"], 12);
  EXPECT_EQ(g["4"]["inputs"]["text"], "a photo of a shiba inu climbing the stairs, seed 5");
  EXPECT_EQ(g["6"]["inputs"]["images"], nlohmann::json::parse(R"(["5", 0])"));
  std::filesystem::remove_all(dir);
}

TEST(ComfyUi, DescribeHoldsWhatChangesTheAnswerOnly) {
  // describe() keys the cache: time-outs and retries must not change it, the graph must.
  BackendConfig a = comfy_config("http://127.0.0.1:8188");
  BackendConfig b = a;
  b.timeout_s = 900;
  b.retries = 7;
  EXPECT_EQ(make_inpainter("comfyui", a)->describe(), make_inpainter("comfyui", b)->describe());
  const auto dir =
      std::filesystem::temp_directory_path() / ("a3syn_describe_" + std::to_string(::getpid()));
  const std::string graph =
      R"({"1": {"class_type": "LoadImage", "inputs": {"image": "{{image}}"}}})";
  write_file_atomic(dir / "g.json", graph);
  b.comfyui_graph_stage2 = dir / "g.json";
  const std::string before = make_inpainter("comfyui", b)->describe();
  EXPECT_NE(before, make_inpainter("comfyui", a)->describe());
  write_file_atomic(dir / "g.json", graph + " ");
  EXPECT_NE(make_inpainter("comfyui", b)->describe(), before);  // same path, new content
  std::filesystem::remove_all(dir);
}

TEST(ComfyUi, BadGraphTemplatesAreInvalidInputNamingTheFile) {
  EXPECT_THROW(
      parse_graph_template(
          R"({"1": {"class_type": "LoadImage", "inputs": {"image": "{{picture}}"}}})", "g.json"),
      InvalidInput);
  try {
    parse_graph_template(R"({"nodes": [], "links": []})", "ui.json");
    FAIL();
  } catch (const InvalidInput& e) {
    EXPECT_NE(std::string(e.what()).find("API Format"), std::string::npos);
    EXPECT_NE(std::string(e.what()).find("ui.json"), std::string::npos);
  }
  EXPECT_THROW(
      parse_graph_template(R"({"1": {"class_type": "KSampler", "inputs": {"seed": "{{seed}}"}}})",
                           "g.json"),
      InvalidInput);  // no {{image}}
  BackendConfig c = comfy_config("http://127.0.0.1:1");
  c.comfyui_graph_stage2 = "/nonexistent/graph.json";
  EXPECT_ANY_THROW(make_inpainter("comfyui", c));
}

TEST(ComfyUi, BuiltInGraphsAreTheDocumentedOnes) {
  const GraphTemplate s1 = builtin_graph(1);
  const GraphTemplate s2 = builtin_graph(2);
  GraphValues v{"img.png", "mask.png", "p", 3, 0.7, 64, 48};
  const nlohmann::json g1 = fill_graph(s1, v);
  const nlohmann::json g2 = fill_graph(s2, v);
  EXPECT_EQ(FakeComfyUi::node(g1, "KSampler")["inputs"]["steps"], 28);
  EXPECT_DOUBLE_EQ(FakeComfyUi::node(g1, "FluxGuidance")["inputs"]["guidance"].get<double>(), 3.5);
  EXPECT_DOUBLE_EQ(
      FakeComfyUi::node(g1, "ControlNetInpaintingAliMamaApply")["inputs"]["strength"].get<double>(),
      0.9);
  EXPECT_DOUBLE_EQ(FakeComfyUi::node(g2, "KSampler")["inputs"]["denoise"].get<double>(), 0.7);
  EXPECT_EQ(FakeComfyUi::node(g2, "LoadImageMask")["inputs"]["image"], "mask.png");
  EXPECT_NE(s1.digest, s2.digest);
}

TEST(ComfyUi, ServerErrorIsBackendErrorWithStatus) {
  FakeComfyUi server;
  server.prompt_fails_500 = true;
  auto inpainter = make_inpainter("comfyui", comfy_config(server.url()));
  const auto e = test::backend_error_of([&] { inpainter->inpaint(make_request()); });
  EXPECT_EQ(e.status, 500);
  EXPECT_NE(e.endpoint.find("/prompt"), std::string::npos);
  EXPECT_TRUE(e.says("CUDA out of memory")) << e.what;
}

TEST(ComfyUi, MalformedJsonIsBackendError) {
  FakeComfyUi server;
  server.upload_malformed = true;
  auto inpainter = make_inpainter("comfyui", comfy_config(server.url()));
  const auto e = test::backend_error_of([&] { inpainter->inpaint(make_request()); });
  EXPECT_EQ(e.status, 200);
  EXPECT_TRUE(e.says("malformed JSON")) << e.what;
}

TEST(ComfyUi, HistoryThatNeverFinishesTimesOut) {
  FakeComfyUi server;
  server.never_finishes = true;
  BackendConfig c = comfy_config(server.url());
  c.timeout_s = 0.3;
  auto inpainter = make_inpainter("comfyui", c);
  const auto start = std::chrono::steady_clock::now();
  const auto e = test::backend_error_of([&] { inpainter->inpaint(make_request()); });
  EXPECT_TRUE(e.says("no image within") && e.says("--backend-timeout")) << e.what;
  EXPECT_LT(std::chrono::steady_clock::now() - start, std::chrono::seconds(3));
}

TEST(ComfyUi, ExecutionErrorAndWrongSizeAreBackendErrors) {
  {
    FakeComfyUi server;
    server.execution_error = true;
    auto inpainter = make_inpainter("comfyui", comfy_config(server.url()));
    const auto e = test::backend_error_of([&] { inpainter->inpaint(make_request()); });
    EXPECT_TRUE(e.says("KSampler: CUDA out of memory")) << e.what;
  }
  FakeComfyUi server;
  server.answer_size_offset = 8;
  auto inpainter = make_inpainter("comfyui", comfy_config(server.url()));
  const auto e = test::backend_error_of([&] { inpainter->inpaint(make_request(24, 16)); });
  EXPECT_TRUE(e.says("32x16 image for a 24x16")) << e.what;
}

}  // namespace
}  // namespace a3syn
