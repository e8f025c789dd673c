#pragma once
// The table the TorchScript plugin (liba3syn_torch.so, torch_backends.cpp) hands to
// torch_loader.cpp. Private to the backends module: torch_backends.h is the public face.
// Both sides are built together from one tree with one compiler, so C++ types cross the
// boundary; kTorchPluginApiVersion catches a plugin left over from another build.
#include <filesystem>
#include <memory>
#include <string>

#include "a3syn/backends/torch_backends.h"

namespace a3syn {

inline constexpr int kTorchPluginApiVersion = 1;

struct TorchPluginApi {
  int version = kTorchPluginApiVersion;
  std::string (*build_info)() = nullptr;
  std::unique_ptr<FeatureExtractor> (*make_extractor)(const std::filesystem::path&,
                                                      const TorchFeatureOptions&) = nullptr;
  std::unique_ptr<ClipScorer> (*make_clip_scorer)(const std::filesystem::path&,
                                                  const std::filesystem::path&,
                                                  const ClipScorerOptions&) = nullptr;
};

}  // namespace a3syn

//! The plugin's one exported symbol.
extern "C" const a3syn::TorchPluginApi* a3syn_torch_plugin_api();
