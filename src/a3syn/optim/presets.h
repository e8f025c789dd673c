#pragma once
// Named sets of options: `paper` is every options struct's default (the paper's reading),
// `robust` our measured departures from it, `features` robust with the guards that matches
// from images (classical or learned features) need (docs/presets.md gives each one's evidence).
#include <string_view>

#include "a3syn/corr/bone_correspondence.h"
#include "a3syn/corr/feature_matching.h"
#include "a3syn/optim/view_filter.h"

namespace a3syn {

enum class Preset { paper, robust, features };

//! What the command line uses when no --preset is given: the preset the benchmark found
//! better on the realistic corruptions (docs/presets.md, "The default"). The options structs
//! keep the paper's values; `paper` names them.
inline constexpr Preset default_preset = Preset::robust;

//! "paper", "robust" or "features"; InvalidInput naming the word otherwise.
Preset preset_from_name(std::string_view name);
//! "paper", "robust" or "features".
std::string_view preset_name(Preset preset);

BoneCorrespondenceOptions correspondence_options(Preset preset);
ViewFilterOptions view_filter_options(Preset preset);
//! Whether the single-view stage keeps the object's depth along its camera's axis
//! (FitOptions::fixed_translation_direction): robust and features yes, paper no.
bool stage1_fixed_depth(Preset preset);
//! The feature matcher's options (FeatureCorrespondence; the ids correspondence reads none):
//! features searches the re-match blocks' matches within 24 px, the others are the defaults.
FeatureMatchOptions feature_match_options(Preset preset);

}  // namespace a3syn
