#include "a3syn/optim/objective.h"

#include <limits>
#include <string>

#include "a3syn/core/errors.h"

namespace a3syn {

FitObjective::FitObjective(const Articulation& model, std::vector<FitView> views,
                           const SdfField* sdf, const LossOptions& options)
    : model_(model),
      views_(std::move(views)),
      active_(views_.size(), true),
      sdf_(sdf),
      options_(options) {
  for (std::size_t c = 0; c < views_.size(); ++c)
    for (const BoneCluster& cl : views_[c].clusters) {
      if (cl.bone < 0 || cl.bone >= model.bone_count())
        throw InvalidInput("view " + std::to_string(c) + ": bone " + std::to_string(cl.bone) +
                           " does not exist");
      if (cl.vertices.empty())
        throw InvalidInput("view " + std::to_string(c) + ": bone cluster without vertices");
      for (int v : cl.vertices)
        if (v < 0 || v >= static_cast<int>(model.vertex_count()))
          throw InvalidInput("view " + std::to_string(c) + ": vertex " + std::to_string(v) +
                             " out of range");
    }
  culling_ = sdf_ && std::isfinite(sdf_->lipschitz());
  for (const Vec4& q : model.influence_q()) q_norm_.push_back(q.norm());
}

SdfLossValue FitObjective::sdf_term(std::vector<Mat34>* slot_bar) {
  const SdfField& sdf = *sdf_;
  const SdfLossOptions& o = options_.sdf;
  const std::size_t nv = model_.vertex_count();
  const std::size_t ns = state_.slot.size();
  const double L = sdf.lipschitz();
  const int* ib = model_.influence_begin().data();
  const int* slot = model_.influence_slot().data();
  exact_.clear();
  bool full = !have_reference_;
  if (!full) {
    slot_change_.resize(ns);
    for (std::size_t s = 0; s < ns; ++s)
      slot_change_[s] = L * (state_.slot[s] - reference_slot_[s]).norm();
    // Upper bound of the minimum, then every vertex whose lower bound reaches below it or 0.
    std::vector<double>& bound = psi_;
    bound.resize(nv);
    double upper = std::numeric_limits<double>::infinity();
    for (std::size_t v = 0; v < nv; ++v) {
      double d = 0.0;
      for (int k = ib[v]; k < ib[v + 1]; ++k) d += slot_change_[slot[k]] * q_norm_[k];
      // A little slack for rounding in the bound itself.
      d = d * (1.0 + 1e-9) + 1e-12;
      bound[v] = d;
      upper = std::min(upper, reference_psi_[v] + d);
    }
    const double threshold = std::max(upper, 0.0);
    for (std::size_t v = 0; v < nv; ++v)
      if (reference_psi_[v] - bound[v] <= threshold) exact_.push_back(static_cast<int>(v));
    full = exact_.size() * 4 > nv;
  }
  if (full) {
    exact_.resize(nv);
    for (std::size_t v = 0; v < nv; ++v) exact_[v] = static_cast<int>(v);
  }
  exact_y_.resize(exact_.size());
  for (std::size_t i = 0; i < exact_.size(); ++i)
    exact_y_[i] = posed_vertex(model_, state_, exact_[i]);
  exact_psi_.resize(exact_.size());
  sdf.values(exact_y_, exact_psi_);
  sdf_lookups_ = exact_.size();
  if (full) {
    reference_slot_ = state_.slot;
    reference_psi_ = exact_psi_;
    have_reference_ = true;
  }
  const SdfLossValue out =
      sdf_loss_from_values(model_, sdf, o, exact_y_, exact_psi_, &exact_, slot_bar);
  // A broken field invalidates the cached reference distances too.
  if (std::isnan(out.value)) have_reference_ = false;
  return out;
}

double FitObjective::bc_term(std::size_t c, double weight, std::vector<Mat34>* slot_bar) {
  return bc_loss(model_, state_, views_[c], weight, slot_bar, &bc_workspace_);
}

void FitObjective::set_active_views(const std::vector<bool>& active) {
  if (active.size() != views_.size())
    throw InvalidInput("active view mask has " + std::to_string(active.size()) + " entries for " +
                       std::to_string(views_.size()) + " views");
  active_ = active;
}

LossTerms FitObjective::evaluate(const VecX& x, VecX* grad) {
  const FitParameters p = unpack(x, model_);
  chain_forward_matrices(model_, p, state_);
  if (sdf_ && !culling_)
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
      if (active_[c]) t.bc += bc_term(c, w, sb);
    t.bc /= active;
  }
  t.rp = rp_loss(model_, p, options_.alpha, options_.lambda_rp, grad);
  double sdf_weighted = 0.0;
  if (sdf_) {
    const SdfLossValue s =
        culling_ ? sdf_term(sb) : sdf_loss(model_, state_, *sdf_, options_.sdf, psi_, sb);
    if (!culling_) sdf_lookups_ = model_.vertex_count();
    t.sdf = s.value;
    t.sdf_pulling = s.pulling;
    sdf_weighted = s.weighted;
  }
  std::vector<Mat34>* wb = nullptr;
  if (model_.translated_count() > 0) {
    t.tp = tp_loss(model_, p, options_.lambda_tp, grad);
    if (grad) {
      world_bar_.assign(model_.node_count(), Mat34::Zero());
      wb = &world_bar_;
    }
    const SeamValue sv = seam_loss(model_, state_, options_.lambda_seam, wb);
    t.seam = sv.value;
    t.seam_gap = sv.max_gap;
  }
  t.total = options_.lambda_bc * t.bc + options_.lambda_rp * t.rp + sdf_weighted +
            options_.lambda_tp * t.tp + options_.lambda_seam * t.seam;
  if (grad) slot_vjp(model_, p, state_, slot_bar_, *grad, wb);
  return t;
}

std::vector<double> FitObjective::view_losses(const VecX& x) {
  const FitParameters p = unpack(x, model_);
  chain_forward_matrices(model_, p, state_);
  state_.y.clear();
  std::vector<double> out;
  for (std::size_t c = 0; c < views_.size(); ++c) out.push_back(bc_term(c, 1.0, nullptr));
  return out;
}

}  // namespace a3syn
