#include "a3syn/optim/presets.h"

#include <string>

#include "a3syn/core/errors.h"

namespace a3syn {

Preset preset_from_name(std::string_view name) {
  if (name == "paper") return Preset::paper;
  if (name == "robust") return Preset::robust;
  if (name == "features") return Preset::features;
  throw InvalidInput("unknown preset \"" + std::string(name) + "\" (paper, robust or features)");
}

std::string_view preset_name(Preset preset) {
  if (preset == Preset::features) return "features";
  return preset == Preset::robust ? "robust" : "paper";
}

BoneCorrespondenceOptions correspondence_options(Preset preset) {
  if (preset == Preset::paper) return {};
  BoneCorrespondenceOptions o = robust_correspondence_options();
  // A wrong match's bone rarely agrees with one 2D similarity, and a relit part matched right
  // often scores below 0.5 (docs/presets.md, "features").
  if (preset == Preset::features) {
    o.verify.inlier_px = 10.0;
    o.tau = 0.25;
  }
  return o;
}

ViewFilterOptions view_filter_options(Preset preset) {
  return preset == Preset::paper ? ViewFilterOptions{} : robust_view_filter_options();
}

bool stage1_fixed_depth(Preset preset) { return preset != Preset::paper; }

FeatureMatchOptions feature_match_options(Preset preset) {
  FeatureMatchOptions o;
  if (preset == Preset::features) o.rematch_search_px = 24.0;
  return o;
}

}  // namespace a3syn
