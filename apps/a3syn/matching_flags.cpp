#include "matching_flags.h"

#include "cli_util.h"

namespace a3syn::cli {

void add_matching_flags(CLI::App& cmd, MatchingFlags& f) {
  const std::string preset = " (default: the preset's)";
  cmd.add_option("--match-ratio", f.ratio,
                 "feature matching: ratio test, best match's descriptor distance at most this "
                 "times the best one elsewhere; 0 = off (docs/features.md)" +
                     preset)
      ->check(CLI::Range(0.0, 1.0));
  cmd.add_option("--match-search-px", f.search_px,
                 "feature matching: guided search, each point's match sought only within this "
                 "many pixels of its predicted position; 0 = off (docs/features.md)" +
                     preset)
      ->check(CLI::NonNegativeNumber);
  cmd.add_option("--match-rematch-search-px", f.rematch_search_px,
                 "feature matching: the guided search radius of the re-match blocks' calls "
                 "(--stage1-rematch, --stage2-rematch); 0 = as --match-search-px" +
                     preset)
      ->check(CLI::NonNegativeNumber);
  cmd.add_option("--match-rematch-shrink", f.rematch_shrink,
                 "feature matching: a stage's k-th re-match searches within "
                 "--match-rematch-search-px times this to the power k-1, never below the "
                 "mutual radius (4 px); 1 = the same radius every time" +
                     preset)
      ->check(CLI::Range(0.0, 1.0));
  cmd.add_option("--match-kinematic-px", f.kinematic_px,
                 "feature matching: kinematic repair, a bone whose matches no 2D similarity "
                 "explains is matched again within this many pixels of where its nearest "
                 "explained ancestor carries it; 0 = off (docs/features.md)" +
                     preset)
      ->check(finite_in(0, 1e4));
  cmd.add_option("--match-kinematic-inlier-px", f.kinematic_inlier_px,
                 "feature matching: the kinematic repair's similarity inlier distance" + preset)
      ->check(finite_in(0.1, 1e4));
  cmd.add_option("--match-search-centre", f.search_centre,
                 "feature matching: the guided search's predicted position, the source pixel "
                 "plus nothing (source), the median displacement of an unguided pass (median) "
                 "or the region's centroid shift (region)" +
                     preset)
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
