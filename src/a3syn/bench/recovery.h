#pragma once
// The recovery experiment of the fitting issue: a known target pose (a clip pose under a
// similarity), exact targets in a few views, a fit from the rest pose with a yaw error, and
// the joint position error of the result. Tests, the speed bench and `a3syn bench fit`
// share it; nothing here reads the target while fitting except through the view targets.
#include <string>
#include <vector>

#include "a3syn/optim/fit.h"
#include "a3syn/optim/targets_io.h"
#include "a3syn/optim/view_filter.h"
#include "a3syn/render/layers.h"

namespace a3syn {

struct RecoveryOptions {
  std::string clip;    //!< clip name; empty = the first clip
  double time = -1.0;  //!< clip time; < 0 = 40% of the clip
  //! Take only the clip's joint rotations (rest translations and scales), so the target is
  //! exactly expressible by A and T; false (the default) is the full clip pose.
  bool rotations_only = false;
  //! Degrees of freedom of the fitted articulation (translations detected from the rig).
  DegreesOfFreedomOptions dof;
  unsigned seed = 1;  //!< target similarity and camera ring offset
  double yaw_error_deg = 20.0;
  int views = 4;  //!< stage-2 views; stage 1 uses the first
  int stage1_steps = 200;
  int stage2_steps = 100;
  //! Learn bone translations in the single view of stage 1 too. Off: one view does not see
  //! depth, and with outlier matches a translated part slides along the view rays there
  //! (docs/degrees_of_freedom.md); stage 2 learns them from all views.
  bool stage1_translations = false;
  //! Stage 1 keeps the global translation's depth along view 0's axis (optim/fit.h).
  bool stage1_fixed_depth = false;
  double outlier_fraction = 0.0;  //!< matches moved to random pixels in every view
  int mirrored_view = -1;         //!< this view's targets mirrored head-to-tail (-1 none)
  FitOptions fit;                 //!< steps are taken from the stage counts above
  BoneCorrespondenceOptions correspondence;
  ViewFilterOptions view_filter;  //!< stage 2's epsilon filter
  //! Which vertices get targets: render's definition, as the pipeline's views use it.
  VisibilityOptions visibility;
  int image_size = 512;
};

struct RecoveryResult {
  double body_length = 0.0;  //!< largest extent of the rest-pose box, target scale
  //! Joint errors are means over the bones that carry skin weight themselves.
  double stage1_error = 0.0;   //!< mean joint error / body length after stage 1 (one view)
  double final_error = 0.0;    //!< after stage 2
  double initial_error = 0.0;  //!< at the start
  //! The clip's rotations as A (and its translations as D for bones that have them) under the
  //! target similarity: the floor of what the parameters can express (clips may also scale).
  double oracle_error = 0.0;
  double oracle_seam_gap = 0.0;   //!< largest seam gap of that pose, body lengths
  double seam_gap = 0.0;          //!< largest seam gap of the result, body lengths
  int translation_dofs = 0;       //!< bones the fit may translate
  int counted_joints = 0;         //!< bones in the joint error
  int translated_bones = 0;       //!< bones whose clip translation or scale differs from rest
  std::vector<double> view_loss;  //!< stage-2 L_BC per view at its start
  std::vector<bool> view_kept;
  //! Stage 2's filter; when no view passed, stage 2 did not run (stage2 = stage 1's end).
  ViewFilterResult view_filter;
  std::vector<double> final_angle_deg;   //!< #B |a_b| of the result
  std::vector<double> target_angle_deg;  //!< #B angle of the clip's rotation relative to rest
  std::vector<int> bone_level;
  //! Mean |a_b| over the leaf bones (no bone child), result and target: what the penalty does
  //! where nothing below a bone constrains it.
  double mean_leaf_angle_deg = 0.0;
  double mean_leaf_target_angle_deg = 0.0;
  int visible_vertices = 0;  //!< in view 0
  FitResult stage1, stage2;
  std::vector<TargetView> targets;  //!< the views' matches as a TARGETS.json would hold them
  FitParameters initial;            //!< the start (rest pose, yaw error)
};

//! The asset with a fit's articulation frozen into its nodes' rest transforms (rotation
//! R exp([a]), translation t + unit * D), so writers and renderers show the fitted pose.
RiggedAsset fitted_asset(const RiggedAsset& asset, const Articulation& model,
                         const FitParameters& p);

//! Bones without a bone child (#leaves, ascending).
std::vector<int> leaf_bones(const Articulation& model);

//! \param asset must have skins and at least one clip (InvalidInput otherwise)
RecoveryResult run_recovery(const RiggedAsset& asset, const RecoveryOptions& options);

}  // namespace a3syn
