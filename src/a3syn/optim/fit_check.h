#pragma once
// Whether a finished fit is a result or a failure (issue 11 item 4): a fit that ran all its
// steps without diverging can still be useless. Three ways are caught: bone targets outside
// the image (targets that cannot belong to that camera), a scale that collapsed or blew up,
// and a final L_BC far above what the targets' own scatter explains.
#include <string>
#include <vector>

#include "a3syn/optim/fit.h"
#include "a3syn/optim/targets_io.h"

namespace a3syn {

struct FitCheckOptions {
  //! A bone target farther than this many pixels outside the image fails the fit.
  double outside_margin_px = 1.0;
  //! Final scale / initial scale beyond this factor (either way) is a collapse.
  double max_scale_change = 10.0;
  //! The final bone error (sqrt L_BC) fails when above noise_factor times the targets' noise
  //! (RMS scatter of the individual matches about their bone's mean offset, at the result)
  //! and above min_error_fraction of the image diagonal: exact targets have no scatter, and
  //! a few pixels of error are never a failure.
  double noise_factor = 3.0;
  double min_error_fraction = 0.02;
};

enum class FitProblem { targets_outside, scale_collapse, loss_above_noise };

struct FitCheck {
  struct Problem {
    FitProblem kind;
    std::string message;  //!< says what was measured; the caller adds what to try
  };
  std::vector<Problem> problems;  //!< empty: the fit is a result
  double noise_px = 0;            //!< RMS scatter of the matches, over every view
  double error_px = 0;            //!< sqrt of the final L_BC
  bool failed() const { return !problems.empty(); }
};

//! \param views the views the fit used (their clusters), \param targets their matches
//! (same order; the scatter is taken over each cluster's vertices)
FitCheck check_fit(const Articulation& model, const std::vector<FitView>& views,
                   const std::vector<TargetView>& targets, const FitParameters& initial,
                   const FitResult& result, const FitCheckOptions& options = {});

}  // namespace a3syn
