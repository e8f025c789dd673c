#pragma once
// The feature matcher's flags (--match-*), one vocabulary for `pose` and `bench cases`.
// A flag left out takes the preset's value (optim/presets.h feature_match_options), so
// `--preset features` carries the matcher's part of the preset as it carries the pipeline's.
#include <optional>
#include <string>

#include <CLI/CLI.hpp>

#include "a3syn/corr/feature_matching.h"
#include "a3syn/optim/presets.h"

namespace a3syn::cli {

struct MatchingFlags {
  std::optional<double> ratio, search_px, rematch_search_px, rematch_shrink, kinematic_px,
      kinematic_inlier_px;
  std::optional<std::string> search_centre;
};

//! Registers the --match-* flags on cmd.
void add_matching_flags(CLI::App& cmd, MatchingFlags& flags);

//! feature_match_options(preset) with every flag given replacing its field.
FeatureMatchOptions matching_options(const MatchingFlags& flags, Preset preset);

}  // namespace a3syn::cli
