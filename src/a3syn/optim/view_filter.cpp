#include "a3syn/optim/view_filter.h"

#include <sstream>

namespace a3syn {

std::vector<double> view_losses(const Articulation& model, const std::vector<FitView>& views,
                                const FitParameters& p, const LossOptions& options) {
  FitObjective objective(model, views, nullptr, options);
  return objective.view_losses(pack(p));
}

ViewFilterResult filter_views(const std::vector<double>& losses, const ViewFilterOptions& o) {
  ViewFilterResult r;
  r.kept.assign(losses.size(), false);
  int kept = 0;
  for (std::size_t c = 0; c < losses.size(); ++c) {
    r.kept[c] = losses[c] < o.epsilon;
    kept += r.kept[c];
  }
  std::ostringstream s;
  s << "epsilon " << o.epsilon << " pixels^2 kept " << kept << " of " << losses.size();
  if (kept <= 1 && losses.size() > 2 && o.keep_ratio > 0.0) {
    const double relaxed = o.keep_ratio * o.epsilon;
    for (std::size_t c = 0; c < losses.size(); ++c)
      if (!r.kept[c] && losses[c] < relaxed) {
        r.kept[c] = true;
        ++kept;
        s << "; kept view " << c << " below " << relaxed;
      }
  }
  if (kept == 0) r.status = ViewFilterStatus::none_passed;
  r.note = s.str();
  return r;
}

}  // namespace a3syn
