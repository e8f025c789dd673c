#pragma once
// Record/replay of backend answers (issue 10, item 3): one JSON file per request under the
// cache directory, named by the SHA-256 of everything that changes the answer.
#include <filesystem>
#include <memory>
#include <string>

#include "a3syn/pipeline/model_backends.h"

namespace a3syn {

//! The key of an inpainting request: the backend's describe() (its settings, never a key),
//! stage, image, mask, prompt, seed, denoise, count. Not the stage-2 round: it changes the
//! answer only through denoise.
std::string inpaint_cache_key(const std::string& backend, const InpaintRequest& request);
//! The key of a verification: describe(), image, prompt.
std::string verify_cache_key(const std::string& backend, const Image& image,
                             const std::string& prompt);

//! dir/inpaint/<key>.json and dir/verify/<key>.json.
class CachedInpainter : public Inpainter {
 public:
  CachedInpainter(std::unique_ptr<Inpainter> inner, std::filesystem::path dir);
  std::string describe() const override { return inner_->describe(); }
  //! A stored answer replays; else inner's answer is stored (atomically) and returned.
  //! InvalidInput naming the file for a stored entry that does not read back.
  std::vector<Image> inpaint(const InpaintRequest& request) override;

 private:
  std::unique_ptr<Inpainter> inner_;
  std::filesystem::path dir_;
};

class CachedVerifier : public Verifier {
 public:
  CachedVerifier(std::unique_ptr<Verifier> inner, std::filesystem::path dir);
  std::string describe() const override { return inner_->describe(); }
  Verdict verify(const Image& image, const std::string& prompt) override;

 private:
  std::unique_ptr<Verifier> inner_;
  std::filesystem::path dir_;
};

}  // namespace a3syn
