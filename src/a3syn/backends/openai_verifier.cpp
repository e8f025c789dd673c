#include "a3syn/backends/openai_verifier.h"

#include <cstdlib>
#include <nlohmann/json.hpp>

#include "a3syn/backends/verdict_parse.h"
#include "a3syn/backends/wire_images.h"
#include "a3syn/core/errors.h"

namespace a3syn {

namespace {

bool ends_with(const std::string& s, const std::string& tail) {
  return s.size() >= tail.size() && s.compare(s.size() - tail.size(), tail.size(), tail) == 0;
}

//! The answer text: a string, or the text parts of a content array.
std::string message_text(const nlohmann::json& content) {
  if (content.is_string()) return content.get<std::string>();
  std::string text;
  if (content.is_array())
    for (const auto& part : content)
      if (part.is_object() && part.value("type", "") == "text" && part.contains("text") &&
          part["text"].is_string())
        text += part["text"].get<std::string>();
  return text;
}

}  // namespace

std::string verifier_question(const std::string& prompt) {
  return "The image shows a 3D object that was posed inside a 3D scene. The intended "
         "description is: \"" +
         prompt +
         "\".\n"
         "Judge two things: does the object's posture match the description, and does the way "
         "it touches and rests on the scene (contact, support, nothing passing through walls "
         "or floors) match it too? Answer with JSON only, in this form: "
         "{\"is_valid\": true, \"reason\": \"one short sentence\"}, with \"is_valid\" true "
         "when both match and false otherwise.";
}

std::string openai_path(const std::string& url, const std::string& resource) {
  std::string prefix = parse_url(url, "--verifier-url").prefix;
  if (ends_with(prefix, "/chat/completions"))
    prefix.resize(prefix.size() - std::string("/chat/completions").size());
  else if (!ends_with(prefix, "/v1"))
    prefix += "/v1";
  return prefix + "/" + resource;
}

OpenAiVerifier::OpenAiVerifier(OpenAiVerifierOptions options)
    : options_(std::move(options)),
      origin_(parse_url(options_.url, "--verifier-url").origin),
      path_(openai_path(options_.url, "chat/completions")) {}

OpenAiVerifier::~OpenAiVerifier() = default;

std::string OpenAiVerifier::describe() const {
  return "openai url=" + options_.url + " model=" + options_.model + " key_env=" + options_.key_env;
}

Verdict OpenAiVerifier::verify(const Image& image, const std::string& prompt) {
  if (image.empty()) throw InvalidInput("verify: empty image");
  HttpClient http(origin_, "--verifier-url", options_.http);
  const char* key = options_.key_env.empty() ? nullptr : std::getenv(options_.key_env.c_str());
  if (key && *key) {
    http.set_header("Authorization", std::string("Bearer ") + key);
    http.add_secret(key);
  }
  const nlohmann::json body = {
      {"model", options_.model},
      {"messages",
       {{{"role", "user"},
         {"content",
          {{{"type", "text"}, {"text", verifier_question(prompt)}},
           {{"type", "image_url"},
            {"image_url", {{"url", "data:image/png;base64," + base64_of(image_png(image))}}}}}}}}},
  };
  nlohmann::json answer;
  try {
    answer = http.post_json(path_, body);
  } catch (const BackendError& e) {
    if (e.status() != 401 && e.status() != 403) throw;
    throw BackendError(e.endpoint(), e.status(),
                       std::string(e.what()) + "; put the key in the environment variable " +
                           options_.key_env + " (--verifier-key-env names another)" +
                           (key && *key ? "" : ", which is not set"));
  }
  const nlohmann::json* content = nullptr;
  if (answer.is_object() && answer.contains("choices") && answer["choices"].is_array() &&
      !answer["choices"].empty()) {
    const nlohmann::json& choice = answer["choices"][0];
    if (choice.is_object() && choice.contains("message") && choice["message"].is_object() &&
        choice["message"].contains("content"))
      content = &choice["message"]["content"];
  }
  if (!content)
    throw BackendError(http.endpoint(path_), 200,
                       "the answer has no choices[0].message.content; is this an "
                       "OpenAI-compatible chat endpoint?");
  return parse_verdict(message_text(*content));
}

}  // namespace a3syn
