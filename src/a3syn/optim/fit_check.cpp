#include "a3syn/optim/fit_check.h"

#include <algorithm>
#include <cmath>
#include <unordered_map>

#include "a3syn/core/camera.h"
#include "a3syn/core/format.h"
#include "a3syn/optim/articulation.h"

namespace a3syn {

FitCheck check_fit(const Articulation& model, const std::vector<FitView>& views,
                   const std::vector<TargetView>& targets, const FitParameters& initial,
                   const FitResult& result, const FitCheckOptions& o) {
  FitCheck check;
  double diagonal = 0, farthest = 0;
  int outside = 0, total = 0;
  std::string outside_views;
  for (std::size_t c = 0; c < views.size(); ++c) {
    const Camera& cam = views[c].camera;
    diagonal = std::max(diagonal, std::hypot(cam.width, cam.height));
    int here = 0;
    for (const BoneCluster& b : views[c].clusters) {
      const Vec2& t = b.target;
      const double beyond = std::max({-t.x(), t.x() - cam.width, -t.y(), t.y() - cam.height, 0.0});
      if (beyond > o.outside_margin_px) ++here;
      farthest = std::max(farthest, beyond);
    }
    total += static_cast<int>(views[c].clusters.size());
    outside += here;
    if (here > 0) outside_views += (outside_views.empty() ? "" : ", ") + std::to_string(c);
  }
  if (outside > 0)
    check.problems.push_back(
        {FitProblem::targets_outside,
         format("%d of %d bone targets lie outside their image (view %s; up to %.0f px beyond "
                "the edge), so they cannot belong to those cameras",
                outside, total, outside_views.c_str(), farthest)});

  const double change = result.parameters.T.scale() / initial.T.scale();
  if (!(change <= o.max_scale_change && change >= 1.0 / o.max_scale_change))
    check.problems.push_back({FitProblem::scale_collapse,
                              format("the scale went from %.4g to %.4g (x%.3g)", initial.T.scale(),
                                     result.parameters.T.scale(), change)});

  // The matches' scatter about their bone's mean offset at the result: what no pose can fit.
  ChainState state;
  chain_forward_matrices(model, result.parameters, state);
  double scatter = 0;
  int clusters = 0;
  for (std::size_t c = 0; c < views.size() && c < targets.size(); ++c) {
    std::unordered_map<int, Vec2> pixel;
    for (const VertexMatch& m : targets[c].matches) pixel[m.vertex] = m.pixel;
    for (const BoneCluster& b : views[c].clusters) {
      std::vector<Vec2> r;
      for (int v : b.vertices)
        if (const auto it = pixel.find(v); it != pixel.end())
          r.push_back(it->second - project(views[c].camera, posed_vertex(model, state, v)));
      if (r.empty()) continue;
      Vec2 mean = Vec2::Zero();
      for (const Vec2& d : r) mean += d;
      mean /= static_cast<double>(r.size());
      double s = 0;
      for (const Vec2& d : r) s += (d - mean).squaredNorm();
      scatter += s / static_cast<double>(r.size());
      ++clusters;
    }
  }
  check.noise_px = clusters ? std::sqrt(scatter / clusters) : 0.0;
  check.error_px = std::sqrt(std::max(result.terms.bc, 0.0));
  const double floor_px = o.min_error_fraction * diagonal;
  if (!(check.error_px <= std::max(o.noise_factor * check.noise_px, floor_px)))
    check.problems.push_back(
        {FitProblem::loss_above_noise,
         format("the final bone error is %.1f px (L_BC %.4g px^2), far above the targets' "
                "noise of %.1f px (limit %.1f px)",
                check.error_px, result.terms.bc, check.noise_px,
                std::max(o.noise_factor * check.noise_px, floor_px))});
  return check;
}

}  // namespace a3syn
