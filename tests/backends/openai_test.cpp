// The openai verifier against a loopback chat endpoint, and the robust answer parser.
#include <gtest/gtest.h>

#include <cstdlib>

#include "a3syn/backends/backend_factory.h"
#include "a3syn/backends/verdict_parse.h"
#include "a3syn/core/errors.h"
#include "fake_servers.h"

namespace a3syn {
namespace {

using test::FakeChat;

BackendConfig chat_config(const std::string& url) {
  BackendConfig c;
  c.verifier_url = url;
  c.verifier_model = "test-vlm";
  c.verifier_key_env = "A3SYN_TEST_VERIFIER_KEY";
  c.timeout_s = 2;
  c.retries = 0;
  return c;
}

TEST(OpenAiVerifier, AsksWithTheImageAndPromptAndBearerKey) {
  FakeChat server;
  ::setenv("A3SYN_TEST_VERIFIER_KEY", "sk-test-secret-123", 1);
  auto verifier = make_verifier("openai", chat_config(server.url()));
  EXPECT_EQ(verifier->describe().find("sk-test"), std::string::npos);
  const InpaintRequest r = test::make_request();
  const Verdict v = verifier->verify(r.image, r.prompt);
  ::unsetenv("A3SYN_TEST_VERIFIER_KEY");
  EXPECT_TRUE(v.valid);
  EXPECT_EQ(v.reason, "the dog stands on the step");

  const auto sent = server.http.requests_to("/v1/chat/completions");
  ASSERT_EQ(sent.size(), 1u);
  EXPECT_EQ(sent[0].headers.find("Authorization")->second, "Bearer sk-test-secret-123");
  const nlohmann::json body = nlohmann::json::parse(sent[0].body);
  EXPECT_EQ(body["model"], "test-vlm");
  const nlohmann::json& parts = body["messages"][0]["content"];
  ASSERT_EQ(parts.size(), 2u);
  const std::string text = parts[0]["text"];
  EXPECT_NE(text.find("\"" + r.prompt + "\""), std::string::npos);
  EXPECT_NE(text.find("posture"), std::string::npos);
  EXPECT_NE(text.find("is_valid"), std::string::npos);
  const std::string url = parts[1]["image_url"]["url"];
  const std::string prefix = "data:image/png;base64,";
  ASSERT_EQ(url.rfind(prefix, 0), 0u);
  EXPECT_EQ(test::decode_base64_png(url.substr(prefix.size())).data, r.image.data);
}

TEST(OpenAiVerifier, NoKeyMeansNoAuthorizationHeaderAndFullUrlsWork) {
  FakeChat server("/api/chat/completions");
  ::unsetenv("A3SYN_TEST_VERIFIER_KEY");
  auto verifier = make_verifier("openai", chat_config(server.url() + "/api/chat/completions"));
  EXPECT_TRUE(verifier->verify(test::make_request().image, "p").valid);
  const auto sent = server.http.requests_to("/api/chat/completions");
  ASSERT_EQ(sent.size(), 1u);
  EXPECT_EQ(sent[0].headers.count("Authorization"), 0u);
}

TEST(OpenAiVerifier, AVerifierThatRejectsEverythingSaysRejectedEachTime) {
  FakeChat server;
  server.content =
      "```json\n{\"is_valid\": false, \"reason\": \"the dog floats above the stairs\"}\n```";
  auto verifier = make_verifier("openai", chat_config(server.url()));
  for (int i = 0; i < 3; ++i) {
    InpaintRequest r = test::make_request(16, 16, 1, 1.0, i);
    const Verdict v = verifier->verify(test::painted(r.image, r.mask, i, 1.0), r.prompt);
    EXPECT_FALSE(v.valid);
    EXPECT_EQ(v.reason, "the dog floats above the stairs");
  }
  EXPECT_EQ(server.http.requests().size(), 3u);
}

TEST(OpenAiVerifier, UnauthorisedNamesTheVariableAndHidesTheKey) {
  FakeChat server;
  server.status = 401;
  server.echoed_key = "sk-wrong-key-999";
  ::setenv("A3SYN_TEST_VERIFIER_KEY", "sk-wrong-key-999", 1);
  auto verifier = make_verifier("openai", chat_config(server.url()));
  const auto e = test::backend_error_of([&] { verifier->verify(test::make_request().image, "p"); });
  EXPECT_EQ(e.status, 401);
  EXPECT_TRUE(e.says("A3SYN_TEST_VERIFIER_KEY") && e.says("***")) << e.what;
  EXPECT_FALSE(e.says("sk-wrong-key-999"));
  ::unsetenv("A3SYN_TEST_VERIFIER_KEY");
}

TEST(OpenAiVerifier, AnAnswerWithoutContentIsBackendErrorUnreadableTextIsInvalid) {
  test::LoopbackServer server;
  server.post("/v1/chat/completions", [](const httplib::Request&, httplib::Response& res) {
    res.set_content("{\"object\": \"error\"}", "application/json");
  });
  server.start();
  auto verifier = make_verifier("openai", chat_config(server.url()));
  EXPECT_THROW(verifier->verify(test::make_request().image, "p"), BackendError);

  FakeChat chat;
  chat.content = "I cannot tell from this picture.";
  auto v2 = make_verifier("openai", chat_config(chat.url()));
  const Verdict v = v2->verify(test::make_request().image, "p");
  EXPECT_FALSE(v.valid);
  EXPECT_NE(v.reason.find("unreadable"), std::string::npos);
}

TEST(VerdictParse, ReadsTheWaysModelsAnswer) {
  EXPECT_TRUE(parse_verdict(R"({"is_valid": true})").valid);
  EXPECT_FALSE(parse_verdict(R"({"is_valid": false})").valid);
  EXPECT_TRUE(parse_verdict("```json\n{\"is_valid\": true}\n```").valid);
  EXPECT_TRUE(
      parse_verdict("Sure! Here is my answer: {\"is_valid\": \"True\"} Hope it helps.").valid);
  EXPECT_FALSE(parse_verdict(R"({"is_valid": "no", "reason": "it sits"})").valid);
  EXPECT_EQ(parse_verdict(R"({"is_valid": "no", "reason": "it sits"})").reason, "it sits");
  EXPECT_TRUE(parse_verdict(R"({"is_valid": "yes"})").valid);
  EXPECT_TRUE(parse_verdict(R"({"is_valid": 1})").valid);
  EXPECT_TRUE(parse_verdict("{'is_valid': True}").valid);  // Python style
  EXPECT_FALSE(parse_verdict("{'is_valid': False}").valid);
  EXPECT_TRUE(parse_verdict(R"({"valid": true})").valid);
  EXPECT_TRUE(parse_verdict("Yes.").valid);
  EXPECT_FALSE(parse_verdict("No, the dog is lying down.").valid);
  EXPECT_TRUE(parse_verdict("**True**").valid);
  // Braces inside strings do not confuse the block finder.
  EXPECT_FALSE(parse_verdict(R"({"reason": "a } brace", "is_valid": false})").valid);
  const Verdict unreadable = parse_verdict("maybe");
  EXPECT_FALSE(unreadable.valid);
  EXPECT_NE(unreadable.reason.find("unreadable"), std::string::npos);
  EXPECT_NE(parse_verdict("").reason.find("empty answer"), std::string::npos);
  EXPECT_FALSE(parse_verdict(R"({"is_valid": "perhaps"})").valid);
}

}  // namespace
}  // namespace a3syn
