#pragma once
// The epsilon view filter of stage 2 (DESIGN.md 5), outside fit(): the caller measures each
// view's L_BC at the start, keeps those below epsilon and branches on the status (no view
// passing means "propose again", not an exception).
#include <string>
#include <vector>

#include "a3syn/optim/objective.h"

namespace a3syn {

struct ViewFilterOptions {
  double epsilon = 1000.0;  //!< pixels^2
  //! Views below keep_ratio * epsilon are kept as well when epsilon keeps at most one of three
  //! or more (not in the paper; 0 = off, the paper's rule).
  double keep_ratio = 0.0;
};

enum class ViewFilterStatus { ok, none_passed };

struct ViewFilterResult {
  std::vector<bool> kept;
  ViewFilterStatus status = ViewFilterStatus::ok;
  std::string note;  //!< what was kept and why, for logs
};

//! L_BC of every view at p.
std::vector<double> view_losses(const Articulation& model, const std::vector<FitView>& views,
                                const FitParameters& p, const LossOptions& options = {});

ViewFilterResult filter_views(const std::vector<double>& losses,
                              const ViewFilterOptions& options = {});

}  // namespace a3syn
