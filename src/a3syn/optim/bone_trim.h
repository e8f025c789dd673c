#pragma once
// Trimming the bones a fit could not explain (ours, not in the paper; docs/presets.md). With
// matches from image features a few bones of a view can be matched to the wrong part of the
// object (a paw to the background, the head to the tail: docs/benchmark.md), and because
// L_BC is a mean of squares those few drag the whole pose. After a fit, a bone whose residual
// |u_b - u*_b| is still far above the view's other bones is taken out, and the caller fits
// again without it. Exact matches leave every residual small, so nothing is trimmed there.
#include <string>
#include <vector>

#include "a3syn/optim/losses.h"

namespace a3syn {

struct BoneTrimOptions {
  //! 0 = off (the paper fits every bone it is given). A bone is trimmed when its residual
  //! exceeds factor times the median residual of its view and min_residual.
  double factor = 0.0;
  //! Pixels at the caller's image size (the pipeline scales it with the view side like
  //! epsilon's square root): a bone this close to its target is never an outlier.
  double min_residual = 32.0;
  //! A view keeps at least this many bones (the largest residuals go first).
  int min_bones = 3;
};

struct BoneTrimResult {
  std::vector<FitView> views;  //!< the input views without the trimmed clusters
  int trimmed = 0;             //!< clusters taken out, over all views
  std::string note;            //!< which (view: bone residual), empty when none
};

//! Residual |u_b - u*_b| (pixels) of every cluster of every view at p, in the views' order.
std::vector<std::vector<double>> bone_residuals(const Articulation& model,
                                                const std::vector<FitView>& views,
                                                const FitParameters& p);

//! Applies the rule to residuals (one list per view, one number per cluster, as
//! bone_residuals gives). InvalidInput when the shapes differ.
BoneTrimResult trim_bones(const std::vector<FitView>& views,
                          const std::vector<std::vector<double>>& residuals,
                          const BoneTrimOptions& options);

}  // namespace a3syn
