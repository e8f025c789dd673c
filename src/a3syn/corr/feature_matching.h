#pragma once
// Dense matching of two feature maps (issue 13): cosine nearest neighbour restricted to a
// region of the target (the proposal's object: the dilated mask), with GeoAware-SC's
// zero-shot options: mutual nearest neighbours and a window soft-argmax around the best cell.
#include <string>
#include <vector>

#include "a3syn/corr/feature_map.h"

namespace a3syn {

//! Where the guided search (FeatureMatchOptions::search_px) expects a source point's match.
enum class SearchCentre {
  source,  //!< at the source pixel itself: the pose is already near the target
  median,  //!< the source pixel plus the median displacement of an unguided first pass's kept
           //!< matches (per axis): the whole object moved, most matches still agree
  region,  //!< the source pixel plus the shift from the source cells' centroid to the region
           //!< cells' centroid (our object against the proposal's dilated mask)
};

//! "source", "median", "region"; InvalidInput for another name.
SearchCentre search_centre_from_name(const std::string& name);
std::string search_centre_name(SearchCentre c);

struct FeatureMatchOptions {
  //! Keep a match only when the target cell's own nearest source cell lies within
  //! mutual_radius pixels of the source (the sources being the points asked for).
  //! On by default: on the cases benchmark's stage-1 pairs it took the bone error from
  //! 26.7 px to 20.9 px (docs/features.md).
  bool mutual = true;
  double mutual_radius = 4.0;
  //! Lowe's ratio test (0 = off): keep a match only when its descriptor distance
  //! sqrt(2 - 2 cos) is at most ratio times that of the best cell farther than ratio_radius
  //! pixels from it: a part that looks like another part elsewhere (the mirror leg) is dropped.
  double ratio = 0.0;
  double ratio_radius = 8.0;
  //! Half side, in cells, of the soft-argmax window around the best cell; 0 = plain argmax.
  int window = 2;
  //! Softmax temperature on cosines in the window (smaller: closer to the argmax).
  double temperature = 0.02;
  //! Guided search (0 = off): a source point's best cell is sought only among the region's
  //! cells within search_px pixels of its predicted position (search_centre), and the mutual
  //! and ratio checks see the same pairs. A correct match of a pose near the target moves a
  //! pixel little, so the far wrong ones (the mirror leg, another part) are never candidates.
  double search_px = 0.0;
  SearchCentre search_centre = SearchCentre::median;
  //! The guided search radius of the re-match blocks' calls instead of search_px (0 = as
  //! search_px); FeatureCorrespondence applies it (CorrespondenceInput::rematch), the matcher
  //! itself reads search_px only.
  double rematch_search_px = 0.0;
  //! Coarse to fine: a stage's k-th re-match searches within rematch_search_px *
  //! rematch_shrink^(k-1), but never below mutual_radius (1 = the same radius every time).
  double rematch_shrink = 1.0;
  //! Kinematic repair (0 = off; FeatureCorrespondence applies it, corr/kinematic_matching.h):
  //! the points of a bone whose matches no 2D similarity explains are matched again within
  //! kinematic_px of where the nearest explained ancestor bone's similarity carries them.
  double kinematic_px = 0.0;
  //! A bone's matches are explained when at least 3 of them, and 30%, lie within this many
  //! pixels of their best similarity's image (BoneVerificationOptions::inlier_px).
  double kinematic_inlier_px = 10.0;
};

struct FeatureMatch {
  Vec2 pixel = Vec2::Zero();  //!< in the target image
  double score = 0;           //!< cosine of the best cell
  bool kept = false;          //!< false: no region cell, or the mutual check failed
};

//! For every source point, its best target cell by cosine among the region's cells, refined by
//! the window soft-argmax; the point's offset from its own cell's centre is carried over (both
//! images see the object at the same scale: same camera, another pose).
//! \param sources pixel points in the source image
//! \param region null (every target cell), or one channel of the target image's size
//!   (cells of size target.cell_x x target.cell_y), 255 = allowed; a cell is allowed when the
//!   pixel under its centre is set
//! \param expected null, or per source point where its match is expected: with
//!   options.search_px > 0 the guided search is centred there instead of at search_centre's
//!   prediction (the kinematic repair, corr/kinematic_matching.h)
//! InvalidInput for maps of different descriptor length, a bad region, or expected targets
//! that are not one finite pixel per point.
std::vector<FeatureMatch> match_features(const FeatureMap& source, const std::vector<Vec2>& sources,
                                         const FeatureMap& target, const Image* region,
                                         const FeatureMatchOptions& options = {},
                                         const std::vector<Vec2>* expected = nullptr);

}  // namespace a3syn
