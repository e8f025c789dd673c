#pragma once
// Dense correspondence between our render of the current pose and a proposal image, as
// vertex -> pixel matches for the bone correspondence (corr/bone_correspondence.h). `ids` is
// exact and needs a proposal that knows its vertices (clip, oracle); feature matching
// (feature_correspondence.h) works on the images alone.
#include <memory>
#include <string>
#include <vector>

#include "a3syn/corr/bone_correspondence.h"
#include "a3syn/pipeline/proposal_source.h"

namespace a3syn {

//! One view as the correspondence sees it.
struct CorrespondenceInput {
  const Camera* camera = nullptr;
  const Image* render = nullptr;                              //!< our render of the current pose
  const Image* proposal = nullptr;                            //!< the proposal image of this view
  const std::vector<Vec2>* render_pixels = nullptr;           //!< #V current pose projections
  const std::vector<std::uint8_t>* render_visible = nullptr;  //!< #V visible in our render
  const VertexPixels* proposal_vertices = nullptr;            //!< from a rendering source, or null
  //! Where the proposal's object may be: the view's dilated (repaint) mask, one channel of the
  //! image's size, 255 = inside; null = anywhere.
  const Image* region = nullptr;
  //! The skeleton of the current pose in our render, or null (the bone joint check,
  //! BoneVerificationOptions::joint_px, and the kinematic repair read it; an audit too).
  const BoneJoints2D* skeleton = nullptr;
  //! #V each vertex's argmax-weight bone (-1 none), or null: the kinematic repair
  //! (FeatureMatchOptions::kinematic_px) reads it.
  const std::vector<int>* vertex_bone = nullptr;
  //! 0: a stage's first match. k >= 1: the stage's k-th match of a pose already fitted, so a
  //! good match moves a pixel little: re-match blocks (Stage1Config::rematch,
  //! Stage2Config::rematch: the pose is the previous block's fit to this same proposal) and a
  //! later stage-2 round's first match (Stage2Config::guided_from_round: the pose is the last
  //! round's fit). FeatureMatchOptions::rematch_search_px and rematch_shrink read it.
  int rematch = 0;
};

class Correspondence {
 public:
  virtual ~Correspondence() = default;
  virtual std::string name() const = 0;
  //! Matches of the vertices visible in our render. InvalidInput when the input lacks what
  //! this method needs.
  virtual std::vector<VertexMatch> match(const CorrespondenceInput& input) = 0;
  //! The matches of several views, in order; a feature matcher extracts every image of them
  //! in one batch (FeatureExtractor::extract_batch). This default calls match per view.
  virtual std::vector<std::vector<VertexMatch>> match_views(
      const std::vector<CorrespondenceInput>& inputs);
};

//! Exact: every vertex visible both in our render and in the proposal, matched to its pixel
//! in the proposal, score 1. Needs input.proposal_vertices.
class IdsCorrespondence : public Correspondence {
 public:
  std::string name() const override { return "ids"; }
  std::vector<VertexMatch> match(const CorrespondenceInput& input) override;
};

}  // namespace a3syn
