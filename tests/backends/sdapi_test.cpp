// /sdapi/v1/img2img against a loopback server: the exact request fields, and connection
// refused, HTTP 500, malformed JSON, a time-out and short answers as BackendError.
#include <gtest/gtest.h>

#include "a3syn/backends/backend_factory.h"
#include "a3syn/core/errors.h"
#include "fake_servers.h"

namespace a3syn {
namespace {

using test::FakeSdApi;
using test::make_request;

BackendConfig sd_config(const std::string& url) {
  BackendConfig c = test::quick_config();
  c.sdapi_url = url;
  return c;
}

test::CaughtError error_of(Inpainter& inpainter, const InpaintRequest& r) {
  return test::backend_error_of([&] { inpainter.inpaint(r); });
}

TEST(SdApi, SendsTheDocumentedFieldsAndDecodesTheBatch) {
  FakeSdApi server;
  auto inpainter = make_inpainter("sdapi", sd_config(server.url()));
  const InpaintRequest r = make_request(40, 24, 2, 0.7, 1234, 3);
  const std::vector<Image> images = inpainter->inpaint(r);

  const auto sent = server.http.requests_to("/sdapi/v1/img2img");
  ASSERT_EQ(sent.size(), 1u);
  const nlohmann::json body = nlohmann::json::parse(sent[0].body);
  ASSERT_EQ(body["init_images"].size(), 1u);
  const Image init = test::decode_base64_png(body["init_images"][0]);
  EXPECT_EQ(init.channels, 3);
  EXPECT_EQ(init.data, r.image.data);
  const Image mask = test::decode_base64_png(body["mask"]);
  ASSERT_EQ(mask.channels, 3);  // opaque black/white, white = repaint
  for (int y = 0; y < r.mask.height; ++y)
    for (int x = 0; x < r.mask.width; ++x) ASSERT_EQ(mask.at(x, y, 1), r.mask.at(x, y) ? 255 : 0);
  EXPECT_EQ(body["inpainting_mask_invert"], 0);
  EXPECT_DOUBLE_EQ(body["denoising_strength"].get<double>(), 0.7);
  EXPECT_EQ(body["prompt"], r.prompt);
  EXPECT_EQ(body["seed"], 1234);
  EXPECT_EQ(body["steps"], 28);
  EXPECT_DOUBLE_EQ(body["cfg_scale"].get<double>(), 3.5);
  EXPECT_EQ(body["width"], 40);
  EXPECT_EQ(body["height"], 24);
  EXPECT_EQ(body["batch_size"], 3);
  EXPECT_FALSE(body.contains("override_settings"));

  ASSERT_EQ(images.size(), 3u);
  for (int i = 0; i < 3; ++i)
    EXPECT_EQ(images[i].data, test::painted(r.image, r.mask, 1234 + i, 0.7).data);
}

TEST(SdApi, ExtraImagesAfterTheBatchAreIgnoredMissingOnesAreAnError) {
  FakeSdApi server;
  server.extra_images = 1;
  auto inpainter = make_inpainter("sdapi", sd_config(server.url()));
  EXPECT_EQ(inpainter->inpaint(make_request(16, 16, 1, 1.0, 1, 2)).size(), 2u);
  server.extra_images = 0;
  server.missing_images = 1;
  EXPECT_TRUE(
      error_of(*inpainter, make_request(16, 16, 1, 1.0, 1, 2)).says("asked for 2 images, got 1"));
}

TEST(SdApi, ConnectionRefusedSaysToStartTheServer) {
  auto inpainter =
      make_inpainter("sdapi", sd_config("http://127.0.0.1:" + std::to_string(test::closed_port())));
  const auto e = error_of(*inpainter, make_request());
  EXPECT_EQ(e.status, 0);
  EXPECT_TRUE(e.says("cannot connect") && e.says("--sdapi-url")) << e.what;
}

TEST(SdApi, Http500IsBackendErrorWithTheStatus) {
  FakeSdApi server;
  server.status = 500;
  auto inpainter = make_inpainter("sdapi", sd_config(server.url()));
  const auto e = error_of(*inpainter, make_request());
  EXPECT_EQ(e.status, 500);
  EXPECT_TRUE(e.says("model failed") && e.says("/sdapi/v1/img2img")) << e.what;
}

TEST(SdApi, MalformedJsonIsBackendError) {
  FakeSdApi server;
  server.malformed = true;
  auto inpainter = make_inpainter("sdapi", sd_config(server.url()));
  EXPECT_TRUE(error_of(*inpainter, make_request()).says("malformed JSON"));
}

TEST(SdApi, ATimeOutIsBackendErrorWithinTheTimeout) {
  FakeSdApi server;
  server.hang = true;
  BackendConfig c = sd_config(server.url());
  c.timeout_s = 0.2;
  auto inpainter = make_inpainter("sdapi", c);
  const auto start = std::chrono::steady_clock::now();
  const auto e = error_of(*inpainter, make_request());
  EXPECT_LT(std::chrono::steady_clock::now() - start, std::chrono::seconds(2));
  server.gate.release();
  EXPECT_EQ(e.status, 0);
  EXPECT_TRUE(e.says("no answer within 0.2 s")) << e.what;
}

TEST(SdApi, BadRequestsAreInvalidInputBeforeAnyTraffic) {
  FakeSdApi server;
  auto inpainter = make_inpainter("sdapi", sd_config(server.url()));
  InpaintRequest r = make_request();
  r.mask = Image(3, 3, 1);
  EXPECT_THROW(inpainter->inpaint(r), InvalidInput);
  r = make_request();
  r.denoise = 0;
  EXPECT_THROW(inpainter->inpaint(r), InvalidInput);
  EXPECT_TRUE(server.http.requests().empty());
}

}  // namespace
}  // namespace a3syn
