#pragma once
// Correspondence from images alone (issue 13): a FeatureExtractor maps our render and the
// proposal to feature maps, and every vertex visible in our render is matched, from its
// projected pixel, to the proposal's most similar cell inside the view's object region (the
// dilated mask). The extractor is the plug-in point: `classical` (corr/classical_features.h)
// now, a learned one (DINOv2 through TorchScript) later.
#include <memory>

#include "a3syn/corr/feature_map.h"
#include "a3syn/corr/feature_matching.h"
#include "a3syn/pipeline/correspondence.h"

namespace a3syn {

class FeatureCorrespondence : public Correspondence {
 public:
  //! InvalidInput for a null extractor.
  //! \param rematch_extractor the maps of the guided re-match calls (CorrespondenceInput::
  //!   rematch > 0 with options.rematch_search_px > 0); null: extractor's. A guided search
  //!   holds each match within its radius, so these maps can trade the coarse context that
  //!   tells far parts apart for finer localisation.
  explicit FeatureCorrespondence(std::unique_ptr<FeatureExtractor> extractor,
                                 FeatureMatchOptions options = {},
                                 std::unique_ptr<FeatureExtractor> rematch_extractor = nullptr);
  //! The extractor's name ("classical", ...).
  std::string name() const override { return extractor_->name(); }
  //! Needs render, proposal, render_pixels and render_visible; reads region when given.
  //! Scores are cosines, so BoneCorrespondenceOptions::tau filters them.
  std::vector<VertexMatch> match(const CorrespondenceInput& input) override;
  //! As match per view, with every render and proposal extracted in one batch.
  std::vector<std::vector<VertexMatch>> match_views(
      const std::vector<CorrespondenceInput>& inputs) override;
  const FeatureMatchOptions& options() const { return options_; }

 private:
  //! The input's region (null when none); InvalidInput naming what is missing.
  const Image* checked_region(const CorrespondenceInput& input) const;
  std::vector<VertexMatch> match_maps(const CorrespondenceInput& input, const Image* region,
                                      const FeatureMap& ours, const FeatureMap& theirs) const;
  //! The extractor for a call: rematch_extractor_ on guided re-match calls when there is one.
  FeatureExtractor& extractor_for(const CorrespondenceInput& input) const;
  std::unique_ptr<FeatureExtractor> extractor_;
  FeatureMatchOptions options_;
  std::unique_ptr<FeatureExtractor> rematch_extractor_;
};

}  // namespace a3syn
