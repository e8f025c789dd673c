#include "a3syn/optim/fit.h"

#include <cmath>
#include <numbers>
#include <sstream>

#include "a3syn/core/errors.h"

namespace a3syn {

namespace {

bool finite(const LossTerms& t) {
  return std::isfinite(t.total) && std::isfinite(t.bc) && std::isfinite(t.rp) &&
         std::isfinite(t.sdf);
}

StepRecord record(int step, const LossTerms& t, const VecX& x, int bones) {
  StepRecord r;
  r.step = step;
  r.terms = t;
  r.bone_angle_deg.resize(bones);
  for (int b = 0; b < bones; ++b)
    r.bone_angle_deg[b] = x.segment<3>(3 * b).norm() * 180.0 / std::numbers::pi;
  return r;
}

}  // namespace

void clamp_joint_limits(std::vector<Vec3>& A, const std::vector<double>& limit) {
  for (std::size_t b = 0; b < A.size() && b < limit.size(); ++b) {
    if (!(limit[b] > 0.0)) continue;
    const double n = A[b].norm();
    if (n > limit[b]) A[b] *= limit[b] / n;
  }
}

FitResult fit(const Articulation& model, const std::vector<FitView>& views, const SdfField* sdf,
              const FitParameters& initial, const FitOptions& o) {
  if (views.empty()) throw InvalidInput("fit needs at least one view with targets");
  for (std::size_t c = 0; c < views.size(); ++c)
    if (views[c].clusters.empty())
      throw InvalidInput("view " + std::to_string(c) + " has no bone targets");
  if (o.steps < 0) throw InvalidInput("step count must not be negative");
  if (!o.max_bone_angle.empty() && static_cast<int>(o.max_bone_angle.size()) != model.bone_count())
    throw InvalidInput("joint limits given for " + std::to_string(o.max_bone_angle.size()) +
                       " bones, the rig has " + std::to_string(model.bone_count()));
  if (!o.fixed_translation_direction.allFinite())
    throw InvalidInput("fixed translation direction must be finite");
  const bool fixed_direction = o.fixed_translation_direction.norm() > 0.0;
  const Vec3 d = fixed_direction ? o.fixed_translation_direction.normalized() : Vec3::Zero();
  const int B = model.bone_count();
  FitObjective objective(model, views, sdf, o.loss);
  VecX x = pack(initial);
  FitResult res;
  Adam adam(static_cast<int>(x.size()), parameter_groups(model, o.learning_rates), o.adam);
  VecX grad(x.size());
  VecX good = x;
  LossTerms good_terms;
  double limit = 0.0;
  for (int step = 0; step <= o.steps; ++step) {
    const bool last = step == o.steps;
    const LossTerms t = objective.evaluate(x, last ? nullptr : &grad);
    if (step == 0) limit = o.divergence_factor * std::max(std::abs(t.total), 1.0);
    const bool bad = !finite(t) || t.total > limit || (!last && !grad.allFinite());
    if (bad) {
      res.diverged = true;
      std::ostringstream s;
      s << "fit diverged at step " << step << " (loss " << t.total
        << (finite(t) ? ", above the limit " : "")
        << (finite(t) ? std::to_string(limit) : std::string())
        << "); keeping the parameters of step " << (step > 0 ? step - 1 : 0);
      res.message = s.str();
      if (step == 0) {
        // Nothing good to keep beyond the input itself.
        good = x;
      }
      break;
    }
    good = x;
    good_terms = t;
    res.steps_done = step;
    if (o.record_log) res.log.push_back(record(step, t, x, B));
    if (last) break;
    adam.step(x, grad);
    if (!o.max_bone_angle.empty() || fixed_direction) {
      FitParameters p = unpack(x, model);
      if (!o.max_bone_angle.empty()) clamp_joint_limits(p.A, o.max_bone_angle);
      if (fixed_direction) p.T.translation -= d * d.dot(p.T.translation - initial.T.translation);
      x = pack(p);
    }
  }
  res.parameters = unpack(good, model);
  res.terms = good_terms;
  return res;
}

}  // namespace a3syn
