#pragma once
// The whole objective of one fit step,
//   L = lambda_BC L_(MV)BC + lambda_RP L_RP + L_SDF + lambda_TP L_TP + lambda_seam L_seam,
// and its gradient in the flat parameter vector; the last two exist only for bones with a
// translation (losses.h). Owns the buffers so a step allocates little.
#include <cmath>
#include <vector>

#include "a3syn/optim/losses.h"

namespace a3syn {

//! The paper's weights (DESIGN.md 5).
struct LossOptions {
  double lambda_bc = 1.0;  //!< lambda_BC = lambda_MVBC
  double lambda_rp = 100.0;
  double alpha = 1.2;  //!< rotation penalty base, alpha^level(b)
  SdfLossOptions sdf;
  //! Translation penalty on D (body lengths^2), ours: see docs/degrees_of_freedom.md.
  double lambda_tp = 100.0;
  //! Seam term (body lengths^2), ours: keeps translated parts attached.
  double lambda_seam = 1e6;
};

struct LossTerms {
  double total = 0.0;  //!< weighted sum
  double bc = 0.0;     //!< L_BC (one view) or L_MVBC (mean over the active views), pixels^2
  double rp = 0.0;     //!< L_RP, radians^2
  double sdf = 0.0;    //!< L_SDF unweighted, metres
  bool sdf_pulling = false;
  double tp = 0.0;        //!< L_TP, body lengths^2 (0 without translated bones)
  double seam = 0.0;      //!< L_seam, body lengths^2
  double seam_gap = 0.0;  //!< largest seam gap, body lengths
};

class FitObjective {
 public:
  //! \param sdf may be null (no scene term); kept by pointer, must outlive the objective
  FitObjective(const Articulation& model, std::vector<FitView> views, const SdfField* sdf,
               const LossOptions& options = {});

  //! Terms at x; when grad is given it is resized to x and set to dL/dx.
  LossTerms evaluate(const VecX& x, VecX* grad);

  //! L_BC of every view at x (the epsilon check of stage 2).
  std::vector<double> view_losses(const VecX& x);

  //! Which views L_MVBC averages over (all by default).
  void set_active_views(const std::vector<bool>& active);
  const std::vector<bool>& active_views() const { return active_; }

  const Articulation& model() const { return model_; }
  const std::vector<FitView>& views() const { return views_; }
  const ChainState& state() const { return state_; }
  const LossOptions& options() const { return options_; }

 private:
  const Articulation& model_;
  std::vector<FitView> views_;
  std::vector<bool> active_;
  const SdfField* sdf_;
  LossOptions options_;
  //! L_BC of view c; with slot_bar, adds weight * gradient.
  double bc_term(std::size_t c, double weight, std::vector<Mat34>* slot_bar);

  ChainState state_;
  std::vector<Mat34> slot_bar_, world_bar_;
  BcWorkspace bc_workspace_;
  std::vector<double> psi_;

  //! L_SDF with the Lipschitz bound of the field: against a reference (slot matrices and
  //! psi of every vertex at some earlier step), |y_v - y_v,ref| <= sum_k |S_s - S_s,ref|_F |q_vk|,
  //! so psi_v lies within L times that of its reference value. Only vertices whose interval
  //! reaches below max(0, min upper bound) are posed and looked up; the rest can neither
  //! penetrate nor be the minimum. The reference is renewed when that set grows past a
  //! quarter of the vertices. Same value and gradient as sdf_loss over all vertices.
  SdfLossValue sdf_term(std::vector<Mat34>* slot_bar);
  bool culling_ = false;
  bool have_reference_ = false;
  std::vector<Mat34> reference_slot_;
  std::vector<double> reference_psi_, slot_change_, q_norm_;
  std::vector<int> exact_;
  std::vector<Vec3> exact_y_;
  std::vector<double> exact_psi_;

 public:
  //! Vertices whose psi was looked up in the last evaluate (all of them without culling).
  std::size_t sdf_lookups() const { return sdf_lookups_; }
  //! Turns the bound-based skipping off (it is on when the field has a finite Lipschitz bound).
  void set_sdf_culling(bool on) {
    culling_ = on && sdf_ && std::isfinite(sdf_->lipschitz());
    have_reference_ = false;
  }

 private:
  std::size_t sdf_lookups_ = 0;
};

}  // namespace a3syn
