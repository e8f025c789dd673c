#include "a3syn/backends/ask_verifier.h"

#include <algorithm>
#include <istream>
#include <ostream>
#include <string>

#include "a3syn/backends/content_hash.h"
#include "a3syn/core/errors.h"
#include "a3syn/core/png_io.h"

namespace a3syn {

AskVerifier::AskVerifier(std::istream& in, std::ostream& out, bool interactive,
                         std::filesystem::path dir)
    : in_(in), out_(out), interactive_(interactive), dir_(std::move(dir)) {}

Verdict AskVerifier::verify(const Image& image, const std::string& prompt) {
  if (!interactive_)
    throw BackendError("ask", 0,
                       "standard input is not a terminal, so nobody can answer; run in a "
                       "terminal or choose --verifier none or openai");
  const std::string bytes(image.data.begin(), image.data.end());
  const std::filesystem::path file = dir_ / ("ask_" + sha256_hex(bytes).substr(0, 16) + ".png");
  write_png(file, image);
  for (;;) {
    out_ << "a3syn: look at " << file.string() << "\n  does the object's posture and its contact "
         << "with the scene match \"" << prompt << "\"? [y/n] " << std::flush;
    std::string line;
    if (!std::getline(in_, line))
      throw BackendError("ask", 0,
                         "no answer (end of input); run in a terminal or choose "
                         "--verifier none or openai");
    std::transform(line.begin(), line.end(), line.begin(),
                   [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
    line.erase(0, line.find_first_not_of(" \t\r"));
    line.erase(line.find_last_not_of(" \t\r") + 1);
    if (line == "y" || line == "yes") return {true, "accepted by the user"};
    if (line == "n" || line == "no") return {false, "rejected by the user"};
  }
}

}  // namespace a3syn
