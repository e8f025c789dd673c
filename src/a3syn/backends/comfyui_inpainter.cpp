#include "a3syn/backends/comfyui_inpainter.h"

#include <algorithm>
#include <chrono>
#include <thread>

#include "a3syn/backends/content_hash.h"
#include "a3syn/backends/wire_images.h"
#include "a3syn/core/errors.h"

namespace a3syn {

namespace {

using nlohmann::json;
using Clock = std::chrono::steady_clock;

std::string percent_encode(const std::string& s) {
  static const char* hex = "0123456789ABCDEF";
  std::string out;
  for (const unsigned char c : s) {
    if (std::isalnum(c) || c == '-' || c == '_' || c == '.' || c == '~') {
      out.push_back(static_cast<char>(c));
    } else {
      out += '%';
      out += hex[c >> 4];
      out += hex[c & 15];
    }
  }
  return out;
}

std::string string_field(const json& j, const char* key) {
  return j.is_object() && j.contains(key) && j[key].is_string() ? j[key].get<std::string>() : "";
}

//! The first image of the finished prompt: SaveImage ("output") results before previews.
const json* first_image(const json& outputs) {
  const json* fallback = nullptr;
  for (const auto& [node, out] : outputs.items()) {
    if (!out.is_object() || !out.contains("images") || !out["images"].is_array()) continue;
    for (const json& image : out["images"]) {
      if (!image.is_object() || string_field(image, "filename").empty()) continue;
      if (string_field(image, "type") == "output") return &image;
      if (!fallback) fallback = &image;
    }
  }
  return fallback;
}

std::string execution_error(const json& status) {
  if (status.contains("messages") && status["messages"].is_array())
    for (const json& m : status["messages"])
      if (m.is_array() && m.size() == 2 && m[0] == "execution_error" && m[1].is_object())
        return string_field(m[1], "node_type") + ": " + string_field(m[1], "exception_message");
  return "no details in the history";
}

}  // namespace

ComfyUiInpainter::ComfyUiInpainter(ComfyUiOptions options)
    : options_(std::move(options)),
      http_(std::make_unique<HttpClient>(options_.url, "--comfyui-url", options_.http)) {}

ComfyUiInpainter::~ComfyUiInpainter() = default;

std::string ComfyUiInpainter::describe() const {
  return "comfyui url=" + options_.url + " stage1=" + options_.stage1.source + "#" +
         options_.stage1.digest.substr(0, 12) + " stage2=" + options_.stage2.source + "#" +
         options_.stage2.digest.substr(0, 12);
}

std::string ComfyUiInpainter::upload(const std::vector<std::uint8_t>& png,
                                     const std::string& name) {
  const std::string content(png.begin(), png.end());
  const HttpResponse r = http_->post_form("/upload/image", {{"image", content, name, "image/png"},
                                                            {"type", "input", "", ""},
                                                            {"overwrite", "true", "", ""}});
  const json answer = http_->parse_json("/upload/image", r);
  const std::string stored = string_field(answer, "name");
  if (stored.empty())
    throw BackendError(http_->endpoint("/upload/image"), r.status, "the answer has no \"name\"");
  const std::string subfolder = string_field(answer, "subfolder");
  return subfolder.empty() ? stored : subfolder + "/" + stored;
}

std::string ComfyUiInpainter::queue(const json& graph) {
  json answer;
  try {
    answer = http_->post_json("/prompt", {{"prompt", graph}, {"client_id", "a3syn"}});
  } catch (const BackendError& e) {
    if (e.status() != 400) throw;
    throw BackendError(e.endpoint(), e.status(),
                       std::string("ComfyUI refused the graph; check its model file names and "
                                   "nodes against the server (docs/backends.md). ") +
                           e.what());
  }
  std::string id = string_field(answer, "prompt_id");
  if (id.empty())
    throw BackendError(http_->endpoint("/prompt"), 200, "the answer has no \"prompt_id\"");
  return id;
}

Image ComfyUiInpainter::wait_and_download(const std::string& prompt_id, int width, int height) {
  const std::string path = "/history/" + percent_encode(prompt_id);
  const auto deadline = Clock::now() + std::chrono::duration<double>(options_.http.timeout_s);
  double pause = options_.first_poll_s;
  for (;;) {
    const json history = http_->get_json(path);
    if (history.is_object() && history.contains(prompt_id) && history[prompt_id].is_object()) {
      const json& entry = history[prompt_id];
      const json status = entry.value("status", json::object());
      if (string_field(status, "status_str") == "error")
        throw BackendError(http_->endpoint(path), 200,
                           "the graph failed on the server: " + execution_error(status));
      const json outputs = entry.value("outputs", json::object());
      if (const json* image = first_image(outputs)) {
        const std::string view =
            "/view?filename=" + percent_encode(string_field(*image, "filename")) +
            "&subfolder=" + percent_encode(string_field(*image, "subfolder")) +
            "&type=" + percent_encode(string_field(*image, "type"));
        const HttpResponse r = http_->get(view);
        return answer_image(std::vector<std::uint8_t>(r.body.begin(), r.body.end()), width, height,
                            http_->endpoint(view), r.status);
      }
      // ComfyUI writes the history entry when the prompt has finished.
      throw BackendError(http_->endpoint(path), 200,
                         "the graph finished without an image; it needs a SaveImage node");
    }
    if (Clock::now() + std::chrono::duration<double>(pause) > deadline)
      throw BackendError(http_->endpoint(path), 0,
                         "no image within " + std::to_string(options_.http.timeout_s) +
                             " s; raise --backend-timeout or check the ComfyUI queue");
    std::this_thread::sleep_for(std::chrono::duration<double>(pause));
    pause = std::min(pause * 2, options_.max_poll_s);
  }
}

std::vector<Image> ComfyUiInpainter::inpaint(const InpaintRequest& request) {
  check_inpaint_request(request);
  const GraphTemplate& graph = request.stage == 2 ? options_.stage2 : options_.stage1;
  const std::vector<std::uint8_t> image = image_png(request.image);
  const std::vector<std::uint8_t> mask = mask_png(request.mask);
  // Content-addressed names: a rerun overwrites the same files instead of piling up new ones.
  GraphValues values;
  values.image = upload(
      image,
      "a3syn_" +
          sha256_hex({reinterpret_cast<const char*>(image.data()), image.size()}).substr(0, 16) +
          ".png");
  values.mask = upload(
      mask,
      "a3syn_mask_" +
          sha256_hex({reinterpret_cast<const char*>(mask.data()), mask.size()}).substr(0, 16) +
          ".png");
  values.prompt = request.prompt;
  values.denoise = request.denoise;
  values.width = request.image.width;
  values.height = request.image.height;
  std::vector<std::string> ids;
  ids.reserve(static_cast<std::size_t>(std::max(request.count, 0)));
  for (int i = 0; i < request.count; ++i) {
    values.seed = request.seed + static_cast<std::uint64_t>(i);
    ids.push_back(queue(fill_graph(graph, values)));
  }
  std::vector<Image> images;
  images.reserve(ids.size());
  for (const std::string& id : ids)
    images.push_back(wait_and_download(id, request.image.width, request.image.height));
  return images;
}

}  // namespace a3syn
