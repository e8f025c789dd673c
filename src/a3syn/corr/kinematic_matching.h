#pragma once
// Kinematic repair of feature matches (issue 13). A limb stays attached to its parent: where
// the parent's pixels went, the child's went nearby. So after the dense match, a bone whose
// matches no 2D similarity explains (a thin leg matched to scattered cells of the other leg,
// the ground or the sky) is matched again, each of its points sought only within a radius of
// where its nearest explained ancestor's similarity carries it; a repaired bone that is then
// explained carries its own children, one that is not keeps its first matches
// (docs/features.md, "Kinematic repair").
#include <vector>

#include "a3syn/corr/feature_matching.h"

namespace a3syn {

//! The bones of the source points.
struct PointBones {
  const std::vector<int>& bone;    //!< per point its bone, -1 for none
  const std::vector<int>& parent;  //!< per bone its nearest ancestor bone, -1 for none
};

struct KinematicRepair {
  //! the input's, with the points of the bones the repair explained replaced
  std::vector<FeatureMatch> matches;
  int explained = 0;  //!< bones with points whose first matches were explained
  int repaired = 0;   //!< bones whose points were matched again
  int recovered = 0;  //!< of those, bones explained after the repair
};

//! \param first match_features(source, points, target, region, options), one per point
//! options.kinematic_px is the repair's search radius (must be > 0), kinematic_inlier_px the
//! similarity's inlier distance. Deterministic.
//! InvalidInput for lists of different lengths, a bone or parent out of range, a parent cycle
//! or options out of range.
KinematicRepair kinematic_repair(const FeatureMap& source, const std::vector<Vec2>& points,
                                 const PointBones& bones, const FeatureMap& target,
                                 const Image* region, const FeatureMatchOptions& options,
                                 const std::vector<FeatureMatch>& first);

}  // namespace a3syn
