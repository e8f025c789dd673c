#include "a3syn/bench/step_benchmark.h"

#include <cmath>
#include <random>

#include "a3syn/bench/synthetic_targets.h"
#include "a3syn/core/bounding_box.h"
#include "a3syn/core/errors.h"
#include "a3syn/core/random_vec.h"

namespace a3syn {

StepBenchmark::StepBenchmark(const RiggedAsset& asset, double visible_fraction, int sdf_resolution,
                             const DegreesOfFreedomOptions& dof) {
  if (!(visible_fraction > 0.0 && visible_fraction <= 1.0))
    throw InvalidInput("visible fraction must be in (0, 1]");
  model_ = std::make_unique<Articulation>(asset, rest_state(asset), degrees_of_freedom(asset, dof));
  const int B = model_->bone_count();
  if (B == 0) throw InvalidInput(asset.source.string() + ": the asset has no skin joints to fit");
  // Rest pose scaled to about a metre.
  ChainState st;
  chain_forward_matrices(*model_, rest_parameters(*model_, Similarity{}), st);
  chain_forward_vertices(*model_, st);
  const double scale = 1.0 / bounding_box(st.y).longest_side();
  const Similarity T = Similarity::from_yaw(scale, 30.0, Vec3::Zero());
  // Targets: a perturbed pose's exact projections, so every term has a gradient.
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(-0.2, 0.2);
  FitParameters target = rest_parameters(*model_, T);
  for (Vec3& a : target.A) a = random_vec3(u, rng);
  for (Vec3& d : target.D) d = 0.1 * random_vec3(u, rng);
  chain_forward_matrices(*model_, target, st);
  chain_forward_vertices(*model_, st);
  const BoundingBox box = bounding_box(st.y);
  FitView view;
  view.camera = orbit_camera(box.center(), 3.0 * box.diagonal(), 60.0, 25.0);
  const int stride = std::max(1, static_cast<int>(std::lround(1.0 / visible_fraction)));
  std::vector<int> vis;
  for (int v = 0; v < vertex_count(); v += stride) vis.push_back(v);
  visible_ = static_cast<int>(vis.size());
  BoneCorrespondenceOptions co;
  co.std_factor = 1e9;  // keep every listed vertex: the step cost is per visible vertex
  view.clusters =
      bone_correspondence(model_->vertex_bone(), B, exact_matches(view.camera, st.y, vis), co)
          .clusters;
  clusters_ = static_cast<int>(view.clusters.size());
  // A floor through the lowest 2% of the object's height.
  const double floor = box.lo.y() + 0.02 * box.size().y();
  const PlaneSdf plane(Vec3::UnitY(), floor);
  const Vec3 pad = Vec3::Constant(0.25 * box.diagonal());
  sdf_ = std::make_unique<GridSdf>(plane, box.lo - pad, box.hi + pad, sdf_resolution);
  objective_ = std::make_unique<FitObjective>(*model_, std::vector<FitView>{view}, sdf_.get());
  x_ = pack(rest_parameters(*model_, T));
  grad_.resize(x_.size());
  adam_ = std::make_unique<Adam>(static_cast<int>(x_.size()), parameter_groups(*model_));
  std::vector<double> psi(st.y.size());
  sdf_->values(st.y, psi);
  for (double p : psi) penetrating_ += p < 0 ? 1 : 0;
}

double StepBenchmark::step() {
  const LossTerms t = objective_->evaluate(x_, &grad_);
  adam_->step(x_, grad_);
  return t.total;
}

}  // namespace a3syn
