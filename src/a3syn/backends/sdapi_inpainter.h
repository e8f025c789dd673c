#pragma once
// Inpainting through /sdapi/v1/img2img (AUTOMATIC1111, Forge, stable-diffusion.cpp server;
// DESIGN.md 6): one request with batch_size = count, seeds seed, seed + 1, ...
#include <memory>
#include <string>

#include "a3syn/backends/http_client.h"
#include "a3syn/pipeline/model_backends.h"

namespace a3syn {

struct SdApiOptions {
  std::string url;         //!< server, e.g. http://127.0.0.1:7860
  int steps = 28;          //!< the paper's sampling steps
  double cfg_scale = 3.5;  //!< the paper's guidance
  std::string model;       //!< override_settings.sd_model_checkpoint; empty = the loaded one
  HttpOptions http;
};

class SdApiInpainter : public Inpainter {
 public:
  explicit SdApiInpainter(SdApiOptions options);
  ~SdApiInpainter() override;
  std::string describe() const override;
  //! BackendError for a failing server, an answer without `count` decodable images of the
  //! request's size, or malformed JSON.
  std::vector<Image> inpaint(const InpaintRequest& request) override;

 private:
  SdApiOptions options_;
  std::unique_ptr<HttpClient> http_;
};

}  // namespace a3syn
