#pragma once
// Learned models from the user's TorchScript files through libtorch (issue 13), an optional
// part of the build: with libtorch (Debian libtorch-dev) found, torch_backends.cpp implements
// these; without it torch_unavailable.cpp says how to get them. Nothing here includes a torch
// header, so the rest of a3syn builds the same either way. docs/features.md says how to
// export the models.
#include <filesystem>
#include <memory>
#include <string>

#include "a3syn/corr/feature_map.h"
#include "a3syn/pipeline/model_backends.h"

namespace a3syn {

//! Whether this build links libtorch.
bool torch_built();
//! One line for `a3syn backends`: the libtorch version and whether CUDA is usable, or why
//! the TorchScript backends are not there.
std::string torch_build_info();

struct TorchFeatureOptions {
  //! The model's square input side: the image is resized (aspect kept) so its longer side is
  //! this, normalised with ImageNet's mean and deviation, and padded with zeros (the mean
  //! colour) to a square. 518 = DINOv2 ViT-B/14's 37 x 37 patches (Zhang et al., CVPR 2024).
  int image_size = 518;
  int patch = 14;  //!< pixels per patch at image_size; image_size must be a multiple
  //! The patch grid upsampled bilinearly by this factor before matching (1 = patch cells).
  int upsample = 1;
  std::string device = "auto";  //!< auto (CUDA when libtorch has it, else CPU), cpu or cuda
};

//! A FeatureExtractor running a TorchScript module: input [1, 3, S, S] float, output either a
//! map [1, C, S/p, S/p] or tokens [1, N, C] with N = (S/p)^2 plus leading class and register
//! tokens (dropped). Cells cover the image only (not the padding), each of unit length.
//! InvalidInput naming the file when it does not load, or naming the option when the options
//! are inconsistent, or when this build has no libtorch.
std::unique_ptr<FeatureExtractor> make_torchscript_extractor(
    const std::filesystem::path& model, const TorchFeatureOptions& options = {});

struct ClipScorerOptions {
  //! CLIP ViT-B/32's input: the shorter side resized to this, a centred square crop,
  //! normalised with CLIP's mean and deviation.
  int image_size = 224;
  std::string device = "auto";
};

//! A ClipScorer from a TorchScript module with methods encode_image([B, 3, S, S] float) and
//! encode_text([B, 77] int64), and CLIP's merges file for our tokenizer
//! (backends/clip_tokenizer.h). InvalidInput naming the file when either does not load or
//! lacks a method, or when this build has no libtorch.
std::unique_ptr<ClipScorer> make_clip_scorer(const std::filesystem::path& model,
                                             const std::filesystem::path& merges,
                                             const ClipScorerOptions& options = {});

}  // namespace a3syn
