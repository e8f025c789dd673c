#pragma once
// The fit's convergence figure for people: a title, the loss terms against the step (log
// scale) beside each bone's rotation angle against the step, axis titles and ticks, and a
// legend naming the bones that moved most (the others are drawn thin and grey).
#include <string>
#include <utility>
#include <vector>

#include "a3syn/core/image.h"
#include "a3syn/optim/fit.h"

namespace a3syn {

struct PlotOptions {
  int width = 1200;
  int height = 520;
  std::string title = "fit convergence";
  //! #B bone names for the legend (empty: "bone k").
  std::vector<std::string> bone_names;
  int legend_bones = 8;  //!< bones with the largest angle change that get a colour and a name
  //! (first step, label) of each phase of a fit run in phases (the pipeline's stage 1 and
  //! stage-2 rounds): a dashed line at that step with the label on top, in both panels, so the
  //! jumps where a new round starts are read as such.
  std::vector<std::pair<int, std::string>> phases;
};

//! RGB plot of the log: left, total / L_BC / L_RP / L_SDF (each where positive) on a log
//! scale; right, log[i].bone_angle_deg against log[i].step. InvalidInput for an empty log.
Image plot_bone_angles(const std::vector<StepRecord>& log, const PlotOptions& options = {});

}  // namespace a3syn
