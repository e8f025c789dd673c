#pragma once
// Named sets of options: `paper` is every options struct's default (the paper's reading),
// `robust` our measured departures from it (docs/presets.md gives each one's evidence).
#include <string_view>

#include "a3syn/corr/bone_correspondence.h"
#include "a3syn/optim/view_filter.h"

namespace a3syn {

enum class Preset { paper, robust };

//! What the command line uses when no --preset is given: the preset the benchmark found
//! better on the realistic corruptions (docs/presets.md, "The default"). The options structs
//! keep the paper's values; `paper` names them.
inline constexpr Preset default_preset = Preset::robust;

//! "paper" or "robust"; InvalidInput naming the word otherwise.
Preset preset_from_name(std::string_view name);
//! "paper" or "robust".
std::string_view preset_name(Preset preset);

BoneCorrespondenceOptions correspondence_options(Preset preset);
ViewFilterOptions view_filter_options(Preset preset);
//! Whether the single-view stage keeps the object's depth along its camera's axis
//! (FitOptions::fixed_translation_direction): robust yes, paper no.
bool stage1_fixed_depth(Preset preset);

}  // namespace a3syn
