#include "matching_flags.h"

#include "cli_util.h"

namespace a3syn::cli {

void add_matching_flags(CLI::App& cmd, MatchingFlags& f) {
  // Every flag is optional: left out, it takes the preset's value (matching_options).
  const auto add = [&cmd](const char* name, auto& field, const std::string& help) {
    return cmd.add_option(name, field, "feature matching: " + help + " (default: the preset's)");
  };
  add("--match-ratio", f.ratio,
      "ratio test, best match's descriptor distance at most this times the best one "
      "elsewhere; 0 = off (docs/features.md)")
      ->check(CLI::Range(0.0, 1.0));
  add("--match-search-px", f.search_px,
      "guided search, each point's match sought only within this many pixels of its "
      "predicted position; 0 = off (docs/features.md)")
      ->check(CLI::NonNegativeNumber);
  add("--match-rematch-search-px", f.rematch_search_px,
      "the guided search radius of the re-match blocks' calls (--stage1-rematch, "
      "--stage2-rematch); 0 = as --match-search-px")
      ->check(CLI::NonNegativeNumber);
  add("--match-rematch-shrink", f.rematch_shrink,
      "a stage's k-th re-match searches within --match-rematch-search-px times this to the "
      "power k-1, never below the mutual radius (4 px); 1 = the same radius every time")
      ->check(CLI::Range(0.0, 1.0));
  add("--match-kinematic-px", f.kinematic_px,
      "kinematic repair, a bone whose matches no 2D similarity explains is matched again "
      "within this many pixels of where its nearest explained ancestor carries it; 0 = off "
      "(docs/features.md)")
      ->check(finite_in(0, 1e4));
  add("--match-kinematic-inlier-px", f.kinematic_inlier_px,
      "the kinematic repair's similarity inlier distance")
      ->check(finite_in(0.1, 1e4));
  add("--match-search-centre", f.search_centre,
      "the guided search's predicted position, the source pixel plus nothing (source), the "
      "median displacement of an unguided pass (median) or the region's centroid shift "
      "(region)")
      ->check(CLI::IsMember({"source", "median", "region"}));
}

FeatureMatchOptions matching_options(const MatchingFlags& f, Preset preset) {
  FeatureMatchOptions o = feature_match_options(preset);
  if (f.ratio) o.ratio = *f.ratio;
  if (f.search_px) o.search_px = *f.search_px;
  if (f.rematch_search_px) o.rematch_search_px = *f.rematch_search_px;
  if (f.rematch_shrink) o.rematch_shrink = *f.rematch_shrink;
  if (f.kinematic_px) o.kinematic_px = *f.kinematic_px;
  if (f.kinematic_inlier_px) o.kinematic_inlier_px = *f.kinematic_inlier_px;
  if (f.search_centre) o.search_centre = search_centre_from_name(*f.search_centre);
  return o;
}

}  // namespace a3syn::cli
