// BackendConfig files, the factory's checks, the HTTP wrapper's retries, and the ask and none
// verifiers.
#include <gtest/gtest.h>

#include <sstream>
#include <thread>

#include "a3syn/backends/ask_verifier.h"
#include "a3syn/backends/backend_factory.h"
#include "a3syn/backends/http_client.h"
#include "a3syn/core/errors.h"
#include "a3syn/core/file_io.h"
#include "a3syn/core/png_io.h"
#include "fake_servers.h"

namespace a3syn {
namespace {

namespace fs = std::filesystem;

fs::path temp_file(const std::string& name, const std::string& text) {
  const fs::path dir =
      fs::temp_directory_path() / ("a3syn_config_test_" + std::to_string(::getpid()));
  write_file_atomic(dir / name, text);
  return dir / name;
}

std::string invalid_input_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const InvalidInput& e) {
    return e.what();
  }
  return "";
}

TEST(BackendConfigFile, ReadsEveryKeyOverTheBaseAndResolvesPathsBesideTheFile) {
  const fs::path file = temp_file("backends.json", R"({
    "comfyui": {"url": "http://gpu:8188", "graph_stage1": "graphs/s1.json", "graph_stage2": "/abs/s2.json"},
    "sdapi": {"url": "http://gpu:7860", "steps": 20, "cfg_scale": 5, "model": "flux1-dev"},
    "verifier": {"url": "http://gpu:8080", "model": "qwen2-vl", "key_env": "MY_KEY"},
    "timeout_s": 60, "connect_timeout_s": 2, "retries": 4, "retry_delay_s": 0.5, "cache": "cache"
  })");
  BackendConfig base;
  base.verifier_model = "kept?";
  const BackendConfig c = read_backend_config(file, base);
  EXPECT_EQ(c.comfyui_url, "http://gpu:8188");
  EXPECT_EQ(c.comfyui_graph_stage1, file.parent_path() / "graphs/s1.json");
  EXPECT_EQ(c.comfyui_graph_stage2, fs::path("/abs/s2.json"));
  EXPECT_EQ(c.sdapi_steps, 20);
  EXPECT_DOUBLE_EQ(c.sdapi_cfg_scale, 5);
  EXPECT_EQ(c.sdapi_model, "flux1-dev");
  EXPECT_EQ(c.verifier_model, "qwen2-vl");
  EXPECT_EQ(c.verifier_key_env, "MY_KEY");
  EXPECT_DOUBLE_EQ(c.timeout_s, 60);
  EXPECT_EQ(c.retries, 4);
  EXPECT_EQ(c.cache_dir, file.parent_path() / "cache");

  const fs::path partial = temp_file("partial.json", R"({"sdapi": {"url": "http://x:1"}})");
  const BackendConfig p = read_backend_config(partial, base);
  EXPECT_EQ(p.verifier_model, "kept?");
  EXPECT_EQ(p.sdapi_steps, 28);
  EXPECT_EQ(p.verifier_key_env, "OPENAI_API_KEY");
}

TEST(BackendConfigFile, BadFilesNameTheFileAndTheKey) {
  const fs::path typo = temp_file("typo.json", R"({"comfyui": {"adress": "http://x"}})");
  std::string what = invalid_input_of([&] { read_backend_config(typo); });
  EXPECT_NE(what.find(typo.string()), std::string::npos);
  EXPECT_NE(what.find("comfyui.adress"), std::string::npos);
  const fs::path type = temp_file("type.json", R"({"retries": "three"})");
  what = invalid_input_of([&] { read_backend_config(type); });
  EXPECT_NE(what.find("'retries': expected an integer"), std::string::npos);
  const fs::path range = temp_file("range.json", R"({"timeout_s": -1})");
  EXPECT_NE(invalid_input_of([&] { read_backend_config(range); }).find("timeout_s"),
            std::string::npos);
  const fs::path broken = temp_file("broken.json", R"({"sdapi": )");
  EXPECT_NE(invalid_input_of([&] { read_backend_config(broken); }).find(broken.string()),
            std::string::npos);
  EXPECT_THROW(read_backend_config("/nonexistent/a3syn.json"), IoError);
}

TEST(BackendFactory, UnknownNamesAndMissingSettingsSayWhatToSet) {
  const BackendConfig none;
  EXPECT_NE(invalid_input_of([&] { make_inpainter("dalle", none); }).find("comfyui, sdapi"),
            std::string::npos);
  EXPECT_NE(invalid_input_of([&] { make_verifier("gpt", none); }).find("openai, ask, none"),
            std::string::npos);
  EXPECT_NE(invalid_input_of([&] { make_inpainter("comfyui", none); }).find("--comfyui-url"),
            std::string::npos);
  EXPECT_NE(invalid_input_of([&] { make_inpainter("sdapi", none); }).find("sdapi.url"),
            std::string::npos);
  EXPECT_NE(invalid_input_of([&] { make_verifier("openai", none); }).find("--verifier-url"),
            std::string::npos);
  BackendConfig bad;
  bad.comfyui_url = "127.0.0.1:8188";  // no scheme
  EXPECT_NE(invalid_input_of([&] { make_inpainter("comfyui", bad); }).find("not an http"),
            std::string::npos);
  // ctest's standard input is not a terminal.
  if (!::isatty(STDIN_FILENO)) {
    EXPECT_NE(invalid_input_of([&] { make_verifier("ask", none); }).find("terminal"),
              std::string::npos);
  }
  const Verdict v = make_verifier("none", none)->verify(Image(2, 2, 3), "p");
  EXPECT_TRUE(v.valid);
}

TEST(HttpClient, ParsesUrlsWithPrefixes) {
  EXPECT_EQ(parse_url("http://127.0.0.1:8188", "x").origin, "http://127.0.0.1:8188");
  EXPECT_EQ(parse_url("http://host/comfy/", "x").prefix, "/comfy");
  EXPECT_EQ(parse_url("https://api.openai.com", "x").origin, "https://api.openai.com:443");
  EXPECT_THROW(parse_url("ftp://host", "x"), InvalidInput);
  EXPECT_THROW(parse_url("http://host:99999", "x"), InvalidInput);
}

TEST(HttpClient, RetriesConnectionErrorsUntilTheServerIsUp) {
  const int port = test::closed_port();
  test::LoopbackServer late;
  late.get("/ping", [](const httplib::Request&, httplib::Response& res) {
    res.set_content("pong", "text/plain");
  });
  std::thread starter([&] {
    std::this_thread::sleep_for(std::chrono::milliseconds(150));
    late.start(port);
  });
  HttpClient http("http://127.0.0.1:" + std::to_string(port), "--test-url", {2, 0.5, 6, 0.05});
  const HttpResponse r = http.get("/ping");
  starter.join();
  EXPECT_EQ(r.status, 200);
  EXPECT_EQ(r.body, "pong");

  HttpClient no_retry("http://127.0.0.1:" + std::to_string(test::closed_port()), "--test-url",
                      {2, 0.5, 0, 0});
  const auto e = test::backend_error_of([&] { no_retry.get("/ping"); });
  EXPECT_EQ(e.status, 0);
  EXPECT_TRUE(e.says("after 1 attempt)") && e.says("--test-url")) << e.what;
}

TEST(WireFormats, Base64EncodesTheRfc4648VectorsAndRoundTrips) {
  const std::pair<const char*, const char*> vectors[] = {{"", ""},
                                                         {"f", "Zg=="},
                                                         {"fo", "Zm8="},
                                                         {"foo", "Zm9v"},
                                                         {"foob", "Zm9vYg=="},
                                                         {"fooba", "Zm9vYmE="},
                                                         {"foobar", "Zm9vYmFy"}};
  for (const auto& [plain, encoded] : vectors) {
    const std::string p = plain;
    EXPECT_EQ(encode_base64(reinterpret_cast<const std::uint8_t*>(p.data()), p.size()), encoded);
  }
  std::vector<std::uint8_t> all(256), back;
  for (int i = 0; i < 256; ++i) all[i] = static_cast<std::uint8_t>(255 - i);
  ASSERT_TRUE(decode_base64(encode_base64(all.data(), all.size()), back));
  EXPECT_EQ(back, all);
}

TEST(AskVerifier, ReadsYesAndNoAsksAgainOtherwiseAndFailsAtTheEnd) {
  const fs::path dir = fs::temp_directory_path() / ("a3syn_ask_test_" + std::to_string(::getpid()));
  std::istringstream in("maybe\ny\nNO\n");
  std::ostringstream out;
  AskVerifier ask(in, out, true, dir);
  const Image image = test::make_request().image;
  EXPECT_TRUE(ask.verify(image, "a dog sits").valid);
  EXPECT_FALSE(ask.verify(image, "a dog sits").valid);
  // The question shows the file the image was written to, twice for the unreadable answer.
  const std::string shown = out.str();
  const std::string marker = "look at ";
  const auto at = shown.find(marker);
  ASSERT_NE(at, std::string::npos);
  const fs::path file = shown.substr(at + marker.size(), shown.find('\n', at) - at - marker.size());
  EXPECT_EQ(read_png(file).data, image.data);
  EXPECT_NE(shown.find("a dog sits"), std::string::npos);
  EXPECT_THROW(ask.verify(image, "a dog sits"), BackendError);  // end of input

  std::istringstream none;
  AskVerifier not_a_terminal(none, out, false, dir);
  EXPECT_THROW(not_a_terminal.verify(image, "p"), BackendError);
  fs::remove_all(dir);
}

}  // namespace
}  // namespace a3syn
