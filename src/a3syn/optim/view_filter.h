#pragma once
// Stage 2's view filter (DESIGN.md 5): views whose L_BC at the start is >= epsilon are left
// out of L_MVBC. It sits beside fit(), not inside it: "no view passes" is the pipeline's
// normal "propose again" branch, so it is a status to branch on, never an exception.
#include <string>
#include <vector>

#include "a3syn/optim/objective.h"

namespace a3syn {

struct ViewFilterOptions {
  double epsilon = 1000.0;  //!< paper: pixels^2 at its image size
  //! Our rescue rule, 0 = off (the paper): when epsilon keeps at most one of three or more
  //! views, those with L_BC below keep_ratio * epsilon are kept too (docs/presets.md).
  double keep_ratio = 0.0;
};

enum class ViewFilterStatus { ok, none_passed };

struct ViewFilterResult {
  std::vector<bool> kept;  //!< one per loss
  ViewFilterStatus status = ViewFilterStatus::ok;
  std::string note;  //!< why views were rescued, or why none passed; empty otherwise
};

//! L_BC of each view at p (pixels^2), in the order of `views`.
std::vector<double> view_losses(const Articulation& model, const std::vector<FitView>& views,
                                const FitParameters& p, const LossOptions& options = {});

//! Keeps the views with loss < epsilon (a non-finite loss never passes); status none_passed
//! when nothing is kept, including for an empty list.
ViewFilterResult filter_views(const std::vector<double>& losses,
                              const ViewFilterOptions& options = {});

//! The views whose `kept` flag is set, in order. InvalidInput when the sizes differ.
std::vector<FitView> kept_views(const std::vector<FitView>& views, const std::vector<bool>& kept);

//! Our robust choice (docs/presets.md): the rescue rule at 3 epsilon.
ViewFilterOptions robust_view_filter_options();

}  // namespace a3syn
