#include "a3syn/optim/presets.h"

#include <string>

#include "a3syn/core/errors.h"

namespace a3syn {

Preset preset_from_name(std::string_view name) {
  if (name == "paper") return Preset::paper;
  if (name == "robust") return Preset::robust;
  throw InvalidInput("unknown preset \"" + std::string(name) + "\" (paper or robust)");
}

std::string_view preset_name(Preset preset) {
  return preset == Preset::robust ? "robust" : "paper";
}

BoneCorrespondenceOptions correspondence_options(Preset preset) {
  return preset == Preset::robust ? robust_correspondence_options() : BoneCorrespondenceOptions{};
}

ViewFilterOptions view_filter_options(Preset preset) {
  return preset == Preset::robust ? robust_view_filter_options() : ViewFilterOptions{};
}

bool stage1_fixed_depth(Preset preset) { return preset == Preset::robust; }

}  // namespace a3syn
