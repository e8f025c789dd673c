#pragma once
// Bone correspondence (DESIGN.md 5): every visible vertex belongs to its argmax-weight bone;
// per bone, the matches of its vertices are filtered (score below tau, then farther than one
// standard deviation from the bone's centre target) and averaged into one 2D target u*_b. The
// optimiser compares it with the mean projection u_b of the same vertex set, recomputed from
// the current pose at every step.
#include <string>
#include <vector>

#include "a3syn/core/math.h"
#include "a3syn/corr/bone_verification.h"

namespace a3syn {

//! One visible vertex of the object in a view and the pixel it was matched to.
struct VertexMatch {
  int vertex = -1;     //!< global vertex index (SkinningData order)
  Vec2 pixel;          //!< matched target pixel (u right, v down)
  double score = 1.0;  //!< similarity of the match (cosine for feature matching)
  int bone = -1;       //!< -1 = the vertex's argmax-weight bone; else this bone
};

//! Where the standard-deviation filter is centred.
enum class FilterCenter {
  mean,    //!< the mean of the bone's targets (the paper)
  median,  //!< the per-axis median: matches at random pixels cannot drag it off the bone
};

//! The deviation the standard-deviation filter compares distances with.
enum class FilterScale {
  rms,     //!< root mean squared distance to the centre (the standard deviation)
  median,  //!< median distance to the centre: random pixels far away cannot widen the disc
};

//! Defaults are the paper's reading; robust_correspondence_options() holds our measured
//! departures (docs/presets.md).
struct BoneCorrespondenceOptions {
  //! Matches with score below tau are dropped. DESIGN.md names the filter, not its value;
  //! 0.5 keeps clear feature matches and drops near-random ones.
  double tau = 0.5;
  //! Matches farther than std_factor deviations from their bone's centre go.
  double std_factor = 1.0;
  FilterCenter center = FilterCenter::mean;
  FilterScale scale = FilterScale::rms;
  //! Applications of the deviation filter, centre and deviation recomputed from the
  //! survivors each time (the paper states one).
  int filter_passes = 1;
  //! Bones with fewer surviving matches are left out of the loss.
  int min_vertices = 1;
  //! Geometric verification of each bone's matches before the deviation filter (off by
  //! default; needs the matches' source pixels): only the inliers of the bone's best
  //! similarity go on, and a bone whose matches agree on none is left out.
  BoneVerificationOptions verify;
};

//! Median centre, two passes, two matches per bone (docs/presets.md says why).
BoneCorrespondenceOptions robust_correspondence_options();

//! One bone's share of a view.
struct BoneCluster {
  int bone = -1;
  std::vector<int> vertices;   //!< the surviving vertices; the source mean is over these
  Vec2 target = Vec2::Zero();  //!< u*_b, mean of their matched pixels
};

struct BoneCorrespondence {
  std::vector<BoneCluster> clusters;  //!< bones in increasing order
  int matches = 0;                    //!< input matches
  int unassigned = 0;                 //!< vertices whose argmax influence is not a bone
  int dropped_score = 0;              //!< below tau
  int dropped_outlier = 0;            //!< beyond one standard deviation
  int dropped_small = 0;              //!< in bones with fewer than min_vertices matches
  int dropped_geometry = 0;           //!< outliers of their bone's similarity (verify)
  int dropped_joints = 0;             //!< in bones the joint check left out (verify)
};

//! \param vertex_bone #V argmax-weight bone per vertex (-1 none), Articulation::vertex_bone
//! \param bone_count number of bones (a match's explicit bone must be below it)
//! \param matches one view's matches
//! InvalidInput (naming the match) for a vertex out of range, a bone that does not exist, a
//! What options.verify reads of the image the matches start from (our render).
struct MatchSource {
  const std::vector<Vec2>* pixels = nullptr;  //!< #V the vertices' pixels
  const BoneJoints2D* skeleton = nullptr;     //!< the bones' joints (verify.joint_px)
};

//! \param source options.verify needs its pixels, and its skeleton for the joint check
//! non-finite pixel or score, or a vertex listed twice; an empty list is InvalidInput too, and
//! so is verification without what it needs of the source.
BoneCorrespondence bone_correspondence(const std::vector<int>& vertex_bone, int bone_count,
                                       const std::vector<VertexMatch>& matches,
                                       const BoneCorrespondenceOptions& options = {},
                                       const MatchSource& source = {});

}  // namespace a3syn
