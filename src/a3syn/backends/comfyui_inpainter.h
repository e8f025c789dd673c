#pragma once
// Inpainting on a ComfyUI server (DESIGN.md 6): upload image and mask, queue the stage's
// API-format graph once per seed, poll the history, download each result.
#include <memory>
#include <string>

#include "a3syn/backends/comfyui_graph.h"
#include "a3syn/backends/http_client.h"
#include "a3syn/pipeline/model_backends.h"

namespace a3syn {

struct ComfyUiOptions {
  std::string url;             //!< server, e.g. http://127.0.0.1:8188
  GraphTemplate stage1;        //!< inpainting graph (request.stage == 1)
  GraphTemplate stage2;        //!< partial-denoise graph (request.stage == 2)
  HttpOptions http;            //!< timeout_s also bounds the wait for each image
  double first_poll_s = 0.05;  //!< history poll interval, doubled up to max_poll_s
  double max_poll_s = 1.0;
};

class ComfyUiInpainter : public Inpainter {
 public:
  explicit ComfyUiInpainter(ComfyUiOptions options);
  ~ComfyUiInpainter() override;
  std::string describe() const override;
  //! Seeds seed .. seed + count - 1, one queued graph each. BackendError for an upload the
  //! server refuses, a graph it rejects, an execution error, no image within timeout_s, or
  //! an image of another size.
  std::vector<Image> inpaint(const InpaintRequest& request) override;

 private:
  std::string upload(const std::vector<std::uint8_t>& png, const std::string& name);
  std::string queue(const nlohmann::json& graph);
  Image wait_and_download(const std::string& prompt_id, int width, int height);

  ComfyUiOptions options_;
  std::unique_ptr<HttpClient> http_;
};

}  // namespace a3syn
