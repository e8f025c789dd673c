#include "a3syn/backends/request_cache.h"

#include <nlohmann/json.hpp>

#include "a3syn/backends/content_hash.h"
#include "a3syn/core/base64.h"
#include "a3syn/core/errors.h"
#include "a3syn/core/file_io.h"
#include "a3syn/core/format.h"
#include "a3syn/core/json_values.h"
#include "a3syn/core/png_io.h"

namespace a3syn {

namespace {

using nlohmann::json;

constexpr const char* kFormat = "a3syn-backend-cache/1";

std::string_view bytes_of(const Image& image) {
  return {reinterpret_cast<const char*>(image.data.data()), image.data.size()};
}

std::string image_shape(const Image& image) {
  return std::to_string(image.width) + "x" + std::to_string(image.height) + "x" +
         std::to_string(image.channels);
}

//! Exact text of a double, so 0.8 and 0.8000000001 are different keys.
std::string exact(double x) { return format("%.17g", x); }

json read_entry(const std::filesystem::path& file) {
  json j = read_json_file(file);
  if (!json_string_is(j, "format", kFormat))
    throw InvalidInput(file.string() + ": not an a3syn backend cache entry (" + kFormat +
                       "); delete it to ask the backend again");
  return j;
}

[[noreturn]] void bad_entry(const std::filesystem::path& file, const std::string& what) {
  throw InvalidInput(file.string() + ": " + what + "; delete it to ask the backend again");
}

}  // namespace

std::string inpaint_cache_key(const std::string& backend, const InpaintRequest& r) {
  return HashBuilder()
      .add("inpaint")
      .add(backend)
      .add(std::to_string(r.stage))
      .add(image_shape(r.image))
      .add(bytes_of(r.image))
      .add(image_shape(r.mask))
      .add(bytes_of(r.mask))
      .add(r.prompt)
      .add(std::to_string(r.seed))
      .add(exact(r.denoise))
      .add(std::to_string(r.count))
      .hex();
}

std::string verify_cache_key(const std::string& backend, const Image& image,
                             const std::string& prompt) {
  return HashBuilder()
      .add("verify")
      .add(backend)
      .add(image_shape(image))
      .add(bytes_of(image))
      .add(prompt)
      .hex();
}

CachedInpainter::CachedInpainter(std::unique_ptr<Inpainter> inner, std::filesystem::path dir)
    : inner_(std::move(inner)), dir_(std::move(dir)) {}

std::vector<Image> CachedInpainter::inpaint(const InpaintRequest& request) {
  const std::string backend = inner_->describe();
  const std::filesystem::path file =
      dir_ / "inpaint" / (inpaint_cache_key(backend, request) + ".json");
  if (std::filesystem::exists(file)) {
    const json entry = read_entry(file);
    if (!entry.contains("images") || !entry["images"].is_array() ||
        entry["images"].size() != static_cast<std::size_t>(request.count))
      bad_entry(file, "expected " + std::to_string(request.count) + " images");
    std::vector<Image> images;
    for (const json& text : entry["images"]) {
      std::vector<std::uint8_t> png;
      if (!text.is_string() || !decode_base64(text.get<std::string>(), png))
        bad_entry(file, "an image is not base64 text");
      images.push_back(decode_png(png, file.string()));
    }
    return images;
  }
  std::vector<Image> images = inner_->inpaint(request);
  // The request's settings in words, for a person reading the cache; images only as answers.
  json entry = {{"format", kFormat},
                {"backend", backend},
                {"request",
                 {{"stage", request.stage},
                  {"round", request.round},
                  {"width", request.image.width},
                  {"height", request.image.height},
                  {"prompt", request.prompt},
                  {"seed", request.seed},
                  {"denoise", request.denoise},
                  {"count", request.count}}},
                {"images", json::array()}};
  for (const Image& image : images) {
    const std::vector<std::uint8_t> png = encode_png(image);
    entry["images"].push_back(encode_base64(png.data(), png.size()));
  }
  write_file_atomic(file, entry.dump(1, ' ', false, json::error_handler_t::replace));
  return images;
}

CachedVerifier::CachedVerifier(std::unique_ptr<Verifier> inner, std::filesystem::path dir)
    : inner_(std::move(inner)), dir_(std::move(dir)) {}

Verdict CachedVerifier::verify(const Image& image, const std::string& prompt) {
  const std::string backend = inner_->describe();
  const std::filesystem::path file =
      dir_ / "verify" / (verify_cache_key(backend, image, prompt) + ".json");
  if (std::filesystem::exists(file)) {
    const json entry = read_entry(file);
    if (!entry.contains("valid") || !entry["valid"].is_boolean() || !entry.contains("reason") ||
        !entry["reason"].is_string())
      bad_entry(file, "expected \"valid\" and \"reason\"");
    return {entry["valid"].get<bool>(), entry["reason"].get<std::string>()};
  }
  Verdict verdict = inner_->verify(image, prompt);
  const json entry = {
      {"format", kFormat},
      {"backend", backend},
      {"request", {{"prompt", prompt}, {"width", image.width}, {"height", image.height}}},
      {"valid", verdict.valid},
      {"reason", verdict.reason}};
  write_file_atomic(file, entry.dump(1, ' ', false, json::error_handler_t::replace));
  return verdict;
}

}  // namespace a3syn
