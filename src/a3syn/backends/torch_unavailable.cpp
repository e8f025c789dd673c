// The TorchScript backends in a build without libtorch: every entry point says how to get
// them (torch_backends.h).
#include "a3syn/backends/torch_backends.h"
#include "a3syn/core/errors.h"

namespace a3syn {
namespace {

[[noreturn]] void not_built(const std::string& what) {
  throw InvalidInput(what +
                     " needs a3syn built with libtorch: install it (Debian: apt-get install "
                     "libtorch-dev) and configure again (cmake reports 'a3syn: libtorch found')");
}

}  // namespace

bool torch_built() { return false; }

std::string torch_build_info() {
  return "not built: libtorch was not found when a3syn was configured";
}

std::unique_ptr<FeatureExtractor> make_torchscript_extractor(const std::filesystem::path&,
                                                             const TorchFeatureOptions&) {
  not_built("--correspondence torchscript");
}

std::unique_ptr<ClipScorer> make_clip_scorer(const std::filesystem::path&,
                                             const std::filesystem::path&,
                                             const ClipScorerOptions&) {
  not_built("--clip-model");
}

}  // namespace a3syn
