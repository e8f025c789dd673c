#pragma once
// The paper's convergence figure: each bone's rotation angle (degrees) against the step, one
// coloured line per bone, drawn into an RGB image by a few lines of our own code.
#include <vector>

#include "a3syn/core/image.h"
#include "a3syn/optim/fit.h"

namespace a3syn {

struct PlotOptions {
  int width = 800;
  int height = 500;
};

//! RGB plot of log[i].bone_angle_deg against log[i].step; axes with ticks and the ranges
//! written in small digits. InvalidInput for an empty log.
Image plot_bone_angles(const std::vector<StepRecord>& log, const PlotOptions& options = {});

}  // namespace a3syn
