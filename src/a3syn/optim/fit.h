#pragma once
// The optimisation loop of DESIGN.md 5: Adam with per-group learning rates over the flat
// parameters, 200 steps for stage 1 (one view, L_BC) and 100 per round for stage 2 (L_MVBC
// over the views it is given: the caller drops views with optim/view_filter.h first). Every
// step is logged; a diverging fit stops and returns its last good parameters.
#include <string>
#include <vector>

#include "a3syn/optim/adam.h"
#include "a3syn/optim/objective.h"

namespace a3syn {

struct FitOptions {
  int steps = 200;  //!< 200 stage 1, 100 per stage-2 round
  LearningRates learning_rates;
  AdamOptions adam;
  LossOptions loss;
  //! A step whose loss is not finite, or above divergence_factor * max(initial loss, 1),
  //! stops the fit.
  double divergence_factor = 1e6;
  //! Joint-limit hook: per bone the largest rotation angle in radians (<= 0: free). The asset
  //! model carries no limits today, so this is empty unless a caller fills it; after every
  //! step a bone beyond its limit is scaled back onto it.
  std::vector<double> max_bone_angle;
  //! A unit direction along which the global translation keeps its initial value (zero:
  //! free). One view cannot see depth, so off matches can push the object along the viewing
  //! direction unopposed; the robust preset's stage 1 fixes it there (docs/presets.md).
  Vec3 fixed_translation_direction = Vec3::Zero();
  bool record_log = true;
};

//! One line of the convergence log: the terms at the parameters before update `step`
//! (the last record, step == steps, is the result).
struct StepRecord {
  int step = 0;
  LossTerms terms;
  std::vector<double> bone_angle_deg;  //!< #B |a_b| in degrees
};

struct FitResult {
  FitParameters parameters;  //!< the last good parameters
  LossTerms terms;           //!< at `parameters`
  std::vector<StepRecord> log;
  int steps_done = 0;
  bool diverged = false;
  std::string message;  //!< why it stopped early, empty when it ran all steps
};

//! \param sdf scene field or null
FitResult fit(const Articulation& model, const std::vector<FitView>& views, const SdfField* sdf,
              const FitParameters& initial, const FitOptions& options = {});

//! Applies the joint-limit hook to A in place (see FitOptions::max_bone_angle).
void clamp_joint_limits(std::vector<Vec3>& A, const std::vector<double>& max_bone_angle);

}  // namespace a3syn
