#pragma once
// The weight-free extractor `classical` (docs/features.md): per cell, box-filtered CIE Lab
// colour and a gradient orientation histogram, sampled at the cell and at four points around
// it, at three scales; each channel standardised over the object's region, each scale block
// normalised. It matches renders of one asset against renders of the same asset (shading,
// colours and silhouettes agree up to the pose change); it knows nothing of semantics, so a
// generated image of another-looking object needs a learned extractor.
#include <vector>

#include "a3syn/corr/feature_map.h"

namespace a3syn {

struct ClassicalFeatureOptions {
  //! Box radii of the scales, fractions of the image's shorter side (at least one pixel).
  //! The coarse scales (6.4% and 12.8%: 33 and 66 px at 512) tell a head from a tail when a
  //! pose change moves parts tens of pixels (docs/features.md: stage-1 pairs of the cases
  //! benchmark, bone error 37.7 px with {0.008, 0.016, 0.032}, 26.7 px with these).
  std::vector<double> scales = {0.016, 0.032, 0.064, 0.128};
  //! Distance of the four outer samples from the cell, in box radii of their scale.
  double ring = 1.5;
  int orientation_bins = 8;  //!< gradient directions, over 360 degrees (signed) or 180
  //! Signed directions tell a dark-to-bright edge from a bright-to-dark one; off (the
  //! direction modulo 180 degrees) a silhouette edge reads the same whether the background
  //! behind it is brighter or darker than the object (a relit proposal's sky).
  bool signed_orientation = true;
  //! Background suppression, a CIE Lab distance (0 = off: every pixel of the mask counts as
  //! the object's). When positive, pixels whose colour lies within about this distance of a
  //! colour on the mask's border (the region's background: sky or scene, never the object,
  //! which the dilated mask holds well inside) are background: the standardising statistics
  //! skip them, their channels are set to the mean (0), the gradients are taken after that
  //! (a silhouette edge then reads "object against nothing" in both images), and cells whose
  //! centre is background get a zero descriptor, which never matches (cosine 0).
  double background_delta_e = 0.0;
  //! Weight of the three colour channels against the gradient channels (all standardised).
  double colour_weight = 1.0;
  //! Shading-invariant colour: lightness plus the log-chromaticities log(R/G) and log(B/G)
  //! of linear RGB instead of CIE Lab. Lambert shading under a white light scales a pixel's
  //! three channels alike, so its chromaticity is the albedo's whatever the light; a tint
  //! multiplies each channel by a constant, which standardising takes out (an added constant
  //! in log). Not with background suppression (its distances are CIE Lab).
  bool log_chroma = false;
  //! Orientation histograms of the two chroma channels too (edges between albedos, which a
  //! light change does not move or flip); 2 x orientation_bins more channels.
  bool chroma_gradients = false;
  //! Weight of the lightness channel and its orientation histogram (the shading-dependent
  //! part of the descriptor) against the others.
  double lightness_weight = 1.0;
  int stride = 2;  //!< cell side in pixels
};

//! Descriptor length: scales x 5 samples x (3 + orientation_bins), plus 2 x orientation_bins
//! per sample with chroma_gradients.
int classical_feature_dim(const ClassicalFeatureOptions& options);

//! The feature map of an image. \param mask as FeatureExtractor::extract; the standardising
//! statistics are taken over its pixels (all pixels when null or empty of set pixels), less
//! the background ones when options.background_delta_e > 0.
//! InvalidInput for an empty image, a mask of another size or options out of range.
FeatureMap classical_features(const Image& image, const Image* mask,
                              const ClassicalFeatureOptions& options = {});

class ClassicalFeatureExtractor : public FeatureExtractor {
 public:
  explicit ClassicalFeatureExtractor(ClassicalFeatureOptions options = {})
      : options_(std::move(options)) {}
  std::string name() const override { return "classical"; }
  FeatureMap extract(const Image& image, const Image* mask) override {
    return classical_features(image, mask, options_);
  }
  const ClassicalFeatureOptions& options() const { return options_; }

 private:
  ClassicalFeatureOptions options_;
};

}  // namespace a3syn
