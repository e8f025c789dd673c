// The TorchScript backends with libtorch (torch_backends.h), built as the plugin
// liba3syn_torch.so that torch_loader.cpp loads on first use. Models run without gradients,
// in eval mode, on the device the options name.
#include "a3syn/backends/torch_backends.h"

#include <torch/script.h>
#include <torch/torch.h>

#include <algorithm>
#include <cmath>

#include "a3syn/backends/clip_tokenizer.h"
#include "a3syn/backends/torch_plugin_api.h"
#include "a3syn/core/errors.h"
#include "a3syn/core/image_resize.h"

namespace a3syn {
namespace {

//! libtorch's messages carry a C++ backtrace after the first line.
std::string first_line(const std::string& s) { return s.substr(0, s.find('\n')); }

// Both models take the command line's one --torch-device.
torch::Device pick_device(const std::string& device) {
  const std::string flag = "--torch-device";
  if (device == "cpu") return torch::kCPU;
  if (device == "cuda") {
    if (!torch::cuda::is_available())
      throw InvalidInput(flag + " cuda: this libtorch has no usable CUDA device");
    return torch::kCUDA;
  }
  if (device != "auto") throw InvalidInput(flag + " " + device + ": use auto, cpu or cuda");
  return torch::cuda::is_available() ? torch::Device(torch::kCUDA) : torch::Device(torch::kCPU);
}

torch::jit::Module load_module(const std::filesystem::path& file, torch::Device device) {
  if (!std::filesystem::is_regular_file(file))
    throw InvalidInput(file.string() + ": no such TorchScript file");
  try {
    torch::jit::Module m = torch::jit::load(file.string(), device);
    m.eval();
    return m;
  } catch (const c10::Error& e) {
    const std::string what = e.what_without_backtrace();
    throw InvalidInput(file.string() + ": not a TorchScript module libtorch " +
                       std::string(TORCH_VERSION) + " can load (" + first_line(what) + ")");
  }
}

//! [1, 3, h, w] float: (rgb / 255 - mean) / std of an RGB image, placed at the top left of a
//! side x side zero tensor.
torch::Tensor normalised_input(const Image& rgb, int side, const float mean[3], const float sd[3]) {
  torch::Tensor t = torch::zeros({1, 3, side, side});
  auto a = t.accessor<float, 4>();
  for (int y = 0; y < rgb.height; ++y)
    for (int x = 0; x < rgb.width; ++x)
      for (int c = 0; c < 3; ++c) a[0][c][y][x] = (rgb.at(x, y, c) / 255.0f - mean[c]) / sd[c];
  return t;
}

std::string shape_text(const torch::Tensor& t) {
  std::string s = "[";
  for (int64_t k = 0; k < t.dim(); ++k) s += (k ? ", " : "") + std::to_string(t.size(k));
  return s + "]";
}

class TorchScriptExtractor : public FeatureExtractor {
 public:
  TorchScriptExtractor(const std::filesystem::path& file, const TorchFeatureOptions& o)
      : file_(file),
        options_(o),
        device_(pick_device(o.device)),
        module_(load_module(file, device_)) {}

  std::string name() const override { return "torchscript"; }

  FeatureMap extract(const Image& image, const Image* mask) override {
    return extract_batch({&image}, {mask}).at(0);
  }

  //! One forward of [N, 3, S, S] for N images (the stage-2 views and their proposals at once).
  std::vector<FeatureMap> extract_batch(const std::vector<const Image*>& images,
                                        const std::vector<const Image*>& masks) override {
    // Masks are not read: a learned extractor needs no statistics of the region.
    if (images.size() != masks.size())
      throw InvalidInput("torchscript features: " + std::to_string(images.size()) + " images and " +
                         std::to_string(masks.size()) + " masks");
    if (images.empty()) return {};
    const int side = options_.image_size;
    static const float mean[3] = {0.485f, 0.456f, 0.406f}, sd[3] = {0.229f, 0.224f, 0.225f};
    struct Fit {
      int rw, rh;
      double s;
    };
    std::vector<Fit> fits;
    std::vector<torch::Tensor> inputs;
    for (const Image* image : images) {
      if (!image || image->empty()) throw InvalidInput("torchscript features of an empty image");
      const Image rgb = to_rgb(*image);
      const double s = static_cast<double>(side) / std::max(rgb.width, rgb.height);
      const int rw = std::clamp(static_cast<int>(std::lround(rgb.width * s)), 1, side);
      const int rh = std::clamp(static_cast<int>(std::lround(rgb.height * s)), 1, side);
      fits.push_back({rw, rh, s});
      inputs.push_back(normalised_input(resize_bilinear(rgb, rw, rh), side, mean, sd));
    }
    torch::Tensor out;
    {
      torch::NoGradGuard no_grad;
      try {
        out = module_.forward({torch::cat(inputs, 0).to(device_)})
                  .toTensor()
                  .to(torch::kCPU, torch::kFloat);
      } catch (const std::exception& e) {
        throw BackendError(file_.string(), 0,
                           std::string("forward failed: ") + first_line(e.what()));
      }
    }
    const auto n = static_cast<int64_t>(images.size());
    if (out.dim() < 1 || out.size(0) != n)
      throw InvalidInput(file_.string() + ": output " + shape_text(out) + " for a batch of " +
                         std::to_string(n) + " images (the first dimension must be the batch)");
    std::vector<FeatureMap> maps;
    for (int64_t k = 0; k < n; ++k)
      maps.push_back(to_map(out.slice(0, k, k + 1), fits[k].rw, fits[k].rh, fits[k].s));
    return maps;
  }

 private:
  //! One image's map from its slice [1, ...] of the output; rw x rh its size at the input.
  FeatureMap to_map(const torch::Tensor& out, int rw, int rh, double s) const {
    const int side = options_.image_size, p = options_.patch;
    const int g = side / p;
    torch::Tensor grid = to_grid(out, g);  // [C, g, g]
    // Only the cells that cover the image, not the padding.
    const int cw = (rw + p - 1) / p, ch = (rh + p - 1) / p;
    grid = grid.index(
        {torch::indexing::Slice(), torch::indexing::Slice(0, ch), torch::indexing::Slice(0, cw)});
    double cell = p / s;
    if (options_.upsample > 1) {
      grid = torch::nn::functional::interpolate(
                 grid.unsqueeze(0),
                 torch::nn::functional::InterpolateFuncOptions()
                     .size(std::vector<int64_t>{ch * options_.upsample, cw * options_.upsample})
                     .mode(torch::kBilinear)
                     .align_corners(false))
                 .squeeze(0);
      cell /= options_.upsample;
    }
    grid = torch::nn::functional::normalize(
        grid, torch::nn::functional::NormalizeFuncOptions().p(2).dim(0).eps(1e-12));
    FeatureMap map;
    map.dim = static_cast<int>(grid.size(0));
    map.height = static_cast<int>(grid.size(1));
    map.width = static_cast<int>(grid.size(2));
    map.cell_x = map.cell_y = cell;
    const torch::Tensor cells = grid.permute({1, 2, 0}).contiguous();  // [h, w, C]
    map.data.assign(cells.data_ptr<float>(), cells.data_ptr<float>() + cells.numel());
    return map;
  }

  //! [C, g, g] from a map [1, C, g, g] or tokens [1, N, C] (leading extra tokens dropped).
  torch::Tensor to_grid(const torch::Tensor& out, int g) const {
    if (out.dim() == 4 && out.size(0) == 1 && out.size(2) == g && out.size(3) == g) return out[0];
    if (out.dim() == 3 && out.size(0) == 1 && out.size(1) >= static_cast<int64_t>(g) * g) {
      const int64_t extra = out.size(1) - static_cast<int64_t>(g) * g;
      return out[0].slice(0, extra).transpose(0, 1).reshape({out.size(2), g, g});
    }
    throw InvalidInput(file_.string() + ": output " + shape_text(out) + " for a " +
                       std::to_string(options_.image_size) + " px input is neither [1, C, " +
                       std::to_string(g) + ", " + std::to_string(g) + "] nor [1, " +
                       std::to_string(g * g) +
                       " (+ class tokens), C] (check --feature-image-size"
                       " and --feature-patch)");
  }

  std::filesystem::path file_;
  TorchFeatureOptions options_;
  torch::Device device_;
  torch::jit::Module module_;
};

class TorchClipScorer : public ClipScorer {
 public:
  TorchClipScorer(const std::filesystem::path& file, const std::filesystem::path& merges,
                  const ClipScorerOptions& o)
      : file_(file),
        options_(o),
        device_(pick_device(o.device)),
        module_(load_module(file, device_)),
        tokenizer_(merges) {
    for (const char* m : {"encode_image", "encode_text"})
      if (!module_.find_method(m))
        throw InvalidInput(file.string() + ": the module has no method " + m +
                           " (docs/features.md shows how to export CLIP with both)");
  }

  std::string describe() const override {
    return "torchscript CLIP " + file_.filename().string() + " (" +
           std::to_string(options_.image_size) + " px, " + (device_.is_cuda() ? "cuda" : "cpu") +
           ")";
  }

  std::vector<double> score(const std::vector<Image>& images, const std::string& prompt) override {
    if (images.empty()) return {};
    const std::vector<std::int32_t> ids = tokenizer_.context(prompt);
    const torch::Tensor text =
        torch::tensor(std::vector<int64_t>(ids.begin(), ids.end()), torch::kLong).reshape({1, -1});
    std::vector<torch::Tensor> batch;
    for (const Image& im : images) batch.push_back(preprocess(im));
    torch::NoGradGuard no_grad;
    torch::Tensor ti, tt;
    try {
      ti = module_.get_method("encode_image")({torch::cat(batch).to(device_)}).toTensor();
      tt = module_.get_method("encode_text")({text.to(device_)}).toTensor();
    } catch (const std::exception& e) {
      throw BackendError(file_.string(), 0,
                         std::string("CLIP encoders failed: ") + first_line(e.what()));
    }
    ti = ti.to(torch::kCPU, torch::kDouble).reshape({static_cast<int64_t>(images.size()), -1});
    tt = tt.to(torch::kCPU, torch::kDouble).reshape({1, -1});
    if (ti.size(1) != tt.size(1))
      throw InvalidInput(file_.string() + ": image embedding " + shape_text(ti) +
                         " and text embedding " + shape_text(tt) + " differ in length");
    const torch::Tensor cos = torch::cosine_similarity(ti, tt.expand_as(ti), 1, 1e-12);
    std::vector<double> out(images.size());
    for (std::size_t k = 0; k < images.size(); ++k)
      out[k] = cos[static_cast<int64_t>(k)].item<double>();
    return out;
  }

 private:
  //! Shorter side to image_size, centred square crop, CLIP's normalisation: [1, 3, S, S].
  torch::Tensor preprocess(const Image& image) const {
    if (image.empty()) throw InvalidInput("CLIP score of an empty image");
    const Image rgb = to_rgb(image);
    const int side = options_.image_size;
    const double s = static_cast<double>(side) / std::min(rgb.width, rgb.height);
    const int rw = std::max(side, static_cast<int>(std::lround(rgb.width * s)));
    const int rh = std::max(side, static_cast<int>(std::lround(rgb.height * s)));
    const Image resized = resize_bilinear(rgb, rw, rh);
    Image crop(side, side, 3);
    const int x0 = (rw - side) / 2, y0 = (rh - side) / 2;
    for (int y = 0; y < side; ++y)
      for (int x = 0; x < side; ++x)
        for (int c = 0; c < 3; ++c) crop.at(x, y, c) = resized.at(x0 + x, y0 + y, c);
    static const float mean[3] = {0.48145466f, 0.4578275f, 0.40821073f};
    static const float sd[3] = {0.26862954f, 0.26130258f, 0.27577711f};
    return normalised_input(crop, side, mean, sd);
  }

  std::filesystem::path file_;
  ClipScorerOptions options_;
  torch::Device device_;
  torch::jit::Module module_;
  ClipTokenizer tokenizer_;
};

std::string build_info() {
  return std::string("libtorch ") + TORCH_VERSION + ", CUDA " +
         (torch::cuda::is_available() ? "available" : "not available (CPU)");
}

std::unique_ptr<FeatureExtractor> make_extractor(const std::filesystem::path& model,
                                                 const TorchFeatureOptions& o) {
  if (o.patch < 1 || o.image_size < o.patch || o.image_size % o.patch != 0)
    throw InvalidInput("--feature-image-size " + std::to_string(o.image_size) +
                       " must be a multiple of --feature-patch " + std::to_string(o.patch));
  if (o.upsample < 1 || o.upsample > 16)
    throw InvalidInput("--feature-upsample " + std::to_string(o.upsample) + ": use 1 to 16");
  return std::make_unique<TorchScriptExtractor>(model, o);
}

std::unique_ptr<ClipScorer> make_clip(const std::filesystem::path& model,
                                      const std::filesystem::path& merges,
                                      const ClipScorerOptions& o) {
  if (o.image_size < 16 || o.image_size > 1024)
    throw InvalidInput("CLIP image size " + std::to_string(o.image_size) + ": use 16 to 1024");
  return std::make_unique<TorchClipScorer>(model, merges, o);
}

}  // namespace
}  // namespace a3syn

extern "C" const a3syn::TorchPluginApi* a3syn_torch_plugin_api() {
  static const a3syn::TorchPluginApi api{a3syn::kTorchPluginApiVersion, a3syn::build_info,
                                         a3syn::make_extractor, a3syn::make_clip};
  return &api;
}
