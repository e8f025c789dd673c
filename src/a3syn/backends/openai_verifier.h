#pragma once
// Verification by a vision-language model behind an OpenAI-compatible chat endpoint (OpenAI,
// vLLM, llama.cpp server, Ollama; DESIGN.md 6). The API key comes from an environment
// variable at request time; it is sent as a bearer token and appears nowhere else.
#include <memory>
#include <string>

#include "a3syn/backends/http_client.h"
#include "a3syn/pipeline/model_backends.h"

namespace a3syn {

struct OpenAiVerifierOptions {
  std::string url;  //!< base URL (…/v1/chat/completions appended) or the full endpoint
  std::string model = "gpt-4o";
  std::string key_env = "OPENAI_API_KEY";  //!< unset or empty = no Authorization header
  HttpOptions http;
};

//! Path from the server root of an API resource ("chat/completions", "models") for a base URL
//! (…/v1 appended unless there) or a full …/chat/completions URL.
std::string openai_path(const std::string& url, const std::string& resource);

//! The words we ask with (the paper's question, in our own words), prompt filled in.
std::string verifier_question(const std::string& prompt);

class OpenAiVerifier : public Verifier {
 public:
  explicit OpenAiVerifier(OpenAiVerifierOptions options);
  ~OpenAiVerifier() override;
  std::string describe() const override;
  //! BackendError when the server fails; an answer it cannot read is an invalid Verdict.
  Verdict verify(const Image& image, const std::string& prompt) override;

 private:
  OpenAiVerifierOptions options_;
  std::string origin_;
  std::string path_;
};

}  // namespace a3syn
