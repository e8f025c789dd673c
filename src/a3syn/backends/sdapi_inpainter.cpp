#include "a3syn/backends/sdapi_inpainter.h"

#include <nlohmann/json.hpp>
#include <sstream>

#include "a3syn/backends/wire_images.h"
#include "a3syn/core/errors.h"

namespace a3syn {

SdApiInpainter::SdApiInpainter(SdApiOptions options)
    : options_(std::move(options)),
      http_(std::make_unique<HttpClient>(options_.url, "--sdapi-url", options_.http)) {}

SdApiInpainter::~SdApiInpainter() = default;

std::string SdApiInpainter::describe() const {
  std::ostringstream s;
  s << "sdapi url=" << options_.url << " steps=" << options_.steps
    << " cfg_scale=" << options_.cfg_scale;
  if (!options_.model.empty()) s << " model=" << options_.model;
  return s.str();
}

std::vector<Image> SdApiInpainter::inpaint(const InpaintRequest& request) {
  check_inpaint_request(request);
  const std::string path = "/sdapi/v1/img2img";
  nlohmann::json body = {
      {"init_images", {base64_of(image_png(request.image))}},
      {"mask", base64_of(mask_png(request.mask))},
      {"inpainting_mask_invert", 0},  // white = repaint
      {"inpainting_fill", 1},         // start from the original pixels under the mask
      {"inpaint_full_res", false},
      {"mask_blur", 0},
      {"denoising_strength", request.denoise},
      {"prompt", request.prompt},
      {"seed", request.seed},
      {"steps", options_.steps},
      {"cfg_scale", options_.cfg_scale},
      {"width", request.image.width},
      {"height", request.image.height},
      {"batch_size", request.count},
      {"n_iter", 1},
      {"send_images", true},
      {"save_images", false},
  };
  if (!options_.model.empty())
    body["override_settings"] = {{"sd_model_checkpoint", options_.model}};
  const nlohmann::json answer = http_->post_json(path, body);
  const std::string endpoint = http_->endpoint(path);
  if (!answer.is_object() || !answer.contains("images") || !answer["images"].is_array())
    throw BackendError(endpoint, 200, "the answer has no \"images\" array");
  const nlohmann::json& images = answer["images"];
  // Servers may append extra pictures (masks, ControlNet maps) after the batch.
  if (images.size() < static_cast<std::size_t>(request.count))
    throw BackendError(endpoint, 200,
                       "asked for " + std::to_string(request.count) + " images, got " +
                           std::to_string(images.size()));
  std::vector<Image> out;
  for (int i = 0; i < request.count; ++i) {
    if (!images[i].is_string())
      throw BackendError(endpoint, 200, "images[" + std::to_string(i) + "] is not a string");
    out.push_back(answer_image_base64(images[i].get<std::string>(), request.image.width,
                                      request.image.height, endpoint, 200));
  }
  return out;
}

}  // namespace a3syn
