#include "a3syn/optim/view_filter.h"

#include <sstream>

#include "a3syn/core/errors.h"

namespace a3syn {

std::vector<double> view_losses(const Articulation& model, const std::vector<FitView>& views,
                                const FitParameters& p, const LossOptions& options) {
  if (views.empty()) return {};
  FitObjective objective(model, views, nullptr, options);
  return objective.view_losses(pack(p));
}

ViewFilterResult filter_views(const std::vector<double>& losses, const ViewFilterOptions& o) {
  ViewFilterResult r;
  r.kept.assign(losses.size(), false);
  int kept = 0;
  for (std::size_t c = 0; c < losses.size(); ++c) {
    r.kept[c] = losses[c] < o.epsilon;
    kept += r.kept[c] ? 1 : 0;
  }
  if (kept <= 1 && losses.size() > 2 && o.keep_ratio > 0.0) {
    const double relaxed = o.keep_ratio * o.epsilon;
    std::ostringstream s;
    s << "epsilon = " << o.epsilon << " pixels^2 kept " << kept << " of " << losses.size()
      << " views; also kept, with L_BC below " << relaxed << ", view";
    int added = 0;
    for (std::size_t c = 0; c < losses.size(); ++c)
      if (!r.kept[c] && losses[c] < relaxed) {
        r.kept[c] = true;
        ++added;
        s << ' ' << c;
      }
    kept += added;
    if (added > 0) r.note = s.str();
  }
  if (kept == 0) {
    r.status = ViewFilterStatus::none_passed;
    std::ostringstream s;
    s << "no view has L_BC below epsilon = " << o.epsilon << " pixels^2 (view losses:";
    for (double l : losses) s << ' ' << l;
    s << ")";
    r.note = s.str();
  }
  return r;
}

std::vector<FitView> kept_views(const std::vector<FitView>& views, const std::vector<bool>& kept) {
  if (kept.size() != views.size())
    throw InvalidInput("view filter has " + std::to_string(kept.size()) + " flags for " +
                       std::to_string(views.size()) + " views");
  std::vector<FitView> out;
  for (std::size_t c = 0; c < views.size(); ++c)
    if (kept[c]) out.push_back(views[c]);
  return out;
}

ViewFilterOptions robust_view_filter_options() {
  ViewFilterOptions o;
  o.keep_ratio = 3.0;
  return o;
}

}  // namespace a3syn
