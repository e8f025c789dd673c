#include "a3syn/optim/bone_trim.h"

#include <algorithm>
#include <numeric>

#include "a3syn/core/errors.h"
#include "a3syn/core/format.h"
#include "a3syn/core/median.h"

namespace a3syn {

std::vector<std::vector<double>> bone_residuals(const Articulation& model,
                                                const std::vector<FitView>& views,
                                                const FitParameters& p) {
  ChainState st;
  chain_forward_matrices(model, p, st);
  std::vector<std::vector<double>> out;
  for (const FitView& v : views) {
    std::vector<double> r;
    for (const Vec2& d : bc_residuals(model, st, v)) r.push_back(d.norm());
    out.push_back(std::move(r));
  }
  return out;
}

BoneTrimResult trim_bones(const std::vector<FitView>& views,
                          const std::vector<std::vector<double>>& residuals,
                          const BoneTrimOptions& o) {
  if (residuals.size() != views.size())
    throw InvalidInput("bone trim: " + std::to_string(residuals.size()) + " residual lists for " +
                       std::to_string(views.size()) + " views");
  BoneTrimResult out;
  out.views = views;
  if (o.factor <= 0) return out;
  for (std::size_t c = 0; c < views.size(); ++c) {
    const std::vector<double>& r = residuals[c];
    const std::size_t n = r.size();
    if (n != views[c].clusters.size())
      throw InvalidInput("bone trim: view " + std::to_string(c) + " has " +
                         std::to_string(views[c].clusters.size()) + " bones and " +
                         std::to_string(n) + " residuals");
    if (n <= static_cast<std::size_t>(std::max(o.min_bones, 0))) continue;
    const double limit = std::max(o.factor * upper_median(r), o.min_residual);
    // Largest residuals first, so min_bones keeps the best-explained ones.
    std::vector<std::size_t> order(n);
    std::iota(order.begin(), order.end(), 0);
    std::sort(order.begin(), order.end(),
              [&](std::size_t a, std::size_t b) { return r[a] > r[b]; });
    std::vector<bool> drop(n, false);
    std::size_t left = n;
    for (std::size_t k : order) {
      if (!(r[k] > limit) || left <= static_cast<std::size_t>(o.min_bones)) break;
      drop[k] = true;
      --left;
    }
    if (left == n) continue;
    std::vector<BoneCluster> kept;
    for (std::size_t k = 0; k < n; ++k) {
      if (!drop[k]) {
        kept.push_back(views[c].clusters[k]);
        continue;
      }
      out.note += format("%sview %zu bone %d (%.0f px)", out.note.empty() ? "" : ", ", c,
                         views[c].clusters[k].bone, r[k]);
      ++out.trimmed;
    }
    out.views[c].clusters = std::move(kept);
  }
  if (out.trimmed > 0) {
    out.note +=
        format(" trimmed (residual above max(%.1f x median, %.0f px))", o.factor, o.min_residual);
  }
  return out;
}

}  // namespace a3syn
