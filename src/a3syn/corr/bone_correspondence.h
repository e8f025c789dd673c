#pragma once
// Bone correspondence (DESIGN.md 5): every visible vertex belongs to its argmax-weight bone;
// per bone, the matches of its vertices are filtered (score below tau, then farther than one
// standard deviation from the bone's centre target, by default the median) and averaged into one 2D target u*_b. The
// optimiser compares it with the mean projection u_b of the same vertex set, recomputed from
// the current pose at every step.
#include <string>
#include <vector>

#include "a3syn/core/math.h"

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
  mean,    //!< the mean of the bone's targets (the plain reading of the paper)
  median,  //!< the per-axis median: matches at random pixels cannot drag it off the bone
};

//! The deviation the standard-deviation filter compares distances with.
enum class FilterScale {
  rms,     //!< root mean squared distance to the centre (the standard deviation)
  median,  //!< median distance to the centre: random pixels far away cannot widen the disc
};

struct BoneCorrespondenceOptions {
  //! Matches with score below tau are dropped. DESIGN.md names the filter, not its value;
  //! 0.5 keeps clear feature matches and drops near-random ones.
  double tau = 0.5;
  //! Matches farther than std_factor standard deviations from their bone's centre go. The
  //! deviation is the root mean squared distance to that centre.
  double std_factor = 1.0;
  //! The paper says "one standard deviation from the mean"; with 30% of the matches at random
  //! pixels the mean of a bone's targets is pulled towards the image centre, the one-sigma
  //! disc around it cuts off part of the bone and keeps outliers, and the single-view fit can
  //! land in a wrong pose (bench fit --outliers 0.3: KhronosFox seed 1 at 111% of the body
  //! length, the example seed 3 at 70%). The median stays on the inliers while they are the
  //! majority, and equals the mean's behaviour on clean targets up to the disc's offset.
  FilterCenter center = FilterCenter::median;
  FilterScale scale = FilterScale::rms;
  //! How often the standard-deviation filter is applied (centre and deviation recomputed from
  //! the survivors each time). The paper states the filter, not a count; with 30% outliers
  //! the first mean is pulled away and a second pass removes what the first could not
  //! (recovery error within 5% of the body length with 2 passes, up to 6% and worse with 1).
  int filter_passes = 2;
  //! Bones with fewer surviving matches than this are left out of the loss. Not in the paper:
  //! a single match cannot be told from an outlier (the disc around one point keeps it), and
  //! a bone pulled to a random pixel bends the single-view fit into a wrong pose (bench fit
  //! --outliers 0.3, 14 assets: with 1 and the mean centre, 9 of 140 runs over seeds 1-10 end
  //! above 5% of the body length, up to 116%; with 2 and the median, 1 of 140, KhronosFox
  //! seed 10). 3 passes all 140 but drops Dragon's two-match bones and costs its
  //! exact-target recovery (seed 5: 3.8% instead of 1.4%), so 2 is the default.
  int min_vertices = 2;
};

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
};

//! \param vertex_bone #V argmax-weight bone per vertex (-1 none), Articulation::vertex_bone
//! \param bone_count number of bones (a match's explicit bone must be below it)
//! \param matches one view's matches
//! InvalidInput (naming the match) for a vertex out of range, a bone that does not exist, a
//! non-finite pixel or score, or a vertex listed twice; an empty list is InvalidInput too.
BoneCorrespondence bone_correspondence(const std::vector<int>& vertex_bone, int bone_count,
                                       const std::vector<VertexMatch>& matches,
                                       const BoneCorrespondenceOptions& options = {});

}  // namespace a3syn
