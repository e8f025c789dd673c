#include "a3syn/optim/objective.h"

#include <string>

#include "a3syn/core/errors.h"

namespace a3syn {

FitObjective::FitObjective(const Articulation& model, std::vector<FitView> views, const SdfField* sdf,
                           const LossOptions& options)
    : model_(model), views_(std::move(views)), active_(views_.size(), true), sdf_(sdf), options_(options) {
  for (std::size_t c = 0; c < views_.size(); ++c)
    for (const BoneCluster& cl : views_[c].clusters) {
      if (cl.bone < 0 || cl.bone >= model.bone_count())
        throw InvalidInput("view " + std::to_string(c) + ": bone " + std::to_string(cl.bone) + " does not exist");
      if (cl.vertices.empty()) throw InvalidInput("view " + std::to_string(c) + ": bone cluster without vertices");
      for (int v : cl.vertices)
        if (v < 0 || v >= static_cast<int>(model.vertex_count()))
          throw InvalidInput("view " + std::to_string(c) + ": vertex " + std::to_string(v) + " out of range");
    }
}

void FitObjective::set_active_views(const std::vector<bool>& active) {
  if (active.size() != views_.size())
    throw InvalidInput("active view mask has " + std::to_string(active.size()) + " entries for " +
                       std::to_string(views_.size()) + " views");
  active_ = active;
}

LossTerms FitObjective::evaluate(const VecX& x, VecX* grad) {
  const FitParameters p = unpack(x, model_.bone_count());
  chain_forward_matrices(model_, p, state_);
  if (sdf_)
    chain_forward_vertices(model_, state_);
  else
    state_.y.clear();
  std::vector<Mat34>* sb = nullptr;
  if (grad) {
    slot_bar_.assign(state_.slot.size(), Mat34::Zero());
    sb = &slot_bar_;
    grad->setZero(x.size());
  }
  LossTerms t;
  int active = 0;
  for (std::size_t c = 0; c < views_.size(); ++c) active += active_[c] ? 1 : 0;
  if (active > 0) {
    const double w = options_.lambda_bc / active;
    for (std::size_t c = 0; c < views_.size(); ++c)
      if (active_[c]) t.bc += bc_loss(model_, state_, views_[c], w, sb);
    t.bc /= active;
  }
  t.rp = rp_loss(model_, p, options_.alpha, options_.lambda_rp, grad);
  double sdf_weighted = 0.0;
  if (sdf_) {
    const SdfLossValue s = sdf_loss(model_, state_, *sdf_, options_.sdf, psi_, sb);
    t.sdf = s.value;
    t.sdf_pulling = s.pulling;
    sdf_weighted = s.weighted;
  }
  t.total = options_.lambda_bc * t.bc + options_.lambda_rp * t.rp + sdf_weighted;
  if (grad) slot_vjp(model_, p, state_, slot_bar_, *grad);
  return t;
}

std::vector<double> FitObjective::view_losses(const VecX& x) {
  const FitParameters p = unpack(x, model_.bone_count());
  chain_forward_matrices(model_, p, state_);
  state_.y.clear();
  std::vector<double> out;
  for (const FitView& v : views_) out.push_back(bc_loss(model_, state_, v, 1.0, nullptr));
  return out;
}

}  // namespace a3syn
