#pragma once
// A person as the verifier: the image is written to a PNG, its path shown, and y/n read back.
// The streams are handed in, so the terminal is the caller's choice (the factory uses
// stdin/stderr, tests use string streams).
#include <filesystem>
#include <iosfwd>

#include "a3syn/pipeline/model_backends.h"

namespace a3syn {

class AskVerifier : public Verifier {
 public:
  //! Images go to dir/ask_<hash>.png; `interactive` false (input is not a terminal) makes
  //! every verify() a BackendError.
  AskVerifier(std::istream& in, std::ostream& out, bool interactive, std::filesystem::path dir);
  std::string describe() const override { return "ask"; }
  //! y / yes accepts, n / no rejects, anything else asks again. BackendError at the end of the
  //! input or when it is not interactive.
  Verdict verify(const Image& image, const std::string& prompt) override;

 private:
  std::istream& in_;
  std::ostream& out_;
  bool interactive_;
  std::filesystem::path dir_;
};

}  // namespace a3syn
