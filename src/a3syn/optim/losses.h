#pragma once
// The loss terms of DESIGN.md 5, each a forward value plus its adjoint into the chain:
//   L_BC  = mean over the view's bones |u_b - u*_b|^2 (pixels^2), u_b the mean projection of
//           the bone's cluster vertices; L_MVBC = mean of L_BC over the views kept by epsilon
//   L_RP  = mean_b alpha^level(b) |a_b|^2
//   L_SDF = min_v psi(y_v) when every psi > 0 (pull to contact), else sum_v |min(psi(y_v), 0)|
//           (push out); weighted by lambda_no-contact resp. lambda_pen.
// Ours, for bones with a translation:
//   L_TP   = mean_m |d_m|^2, d in rest body lengths
//   L_seam = mean_seams |g_s|^2 / l^2, g_s a seam's gap (Articulation::Seam) without the
//            similarity, l the rest body length: blended vertices between two skeletons stay
//            as close to each bone as they were at zero articulation.
// Adjoints go to per-slot 3x4 sums (BC, SDF) or straight into the flat gradient (RP).
#include <vector>

#include "a3syn/core/camera.h"
#include "a3syn/corr/bone_correspondence.h"
#include "a3syn/optim/articulation.h"
#include "a3syn/scene/sdf_field.h"

namespace a3syn {

//! One view of a fit: its camera and its bone clusters (corr/bone_correspondence.h).
struct FitView {
  Camera camera;
  std::vector<BoneCluster> clusters;
};

//! Scratch of bc_loss, kept by a caller that evaluates it every step.
struct BcWorkspace {
  std::vector<Vec3> projected;  //!< per cluster vertex (x/z', y/z', 1/z'), z' = -z
  std::vector<Mat34> slot_bar_camera;
};

//! L_BC of one view; the one implementation the fit objective and the tests use. When
//! slot_bar is given, adds weight * dL_BC/dS to it. Uses state.y when it holds the posed
//! vertices, else poses the cluster vertices here.
double bc_loss(const Articulation& model, const ChainState& state, const FitView& view,
               double weight, std::vector<Mat34>* slot_bar, BcWorkspace* workspace = nullptr);

//! Bone residuals u_b - u*_b of one view (one per cluster), for reports.
std::vector<Vec2> bc_residuals(const Articulation& model, const ChainState& state,
                               const FitView& view);

//! L_RP; when grad is given adds weight * dL_RP/dA to its articulation block.
double rp_loss(const Articulation& model, const FitParameters& p, double alpha, double weight,
               VecX* grad);

//! L_TP; when grad is given adds weight * dL_TP/dD to its bone-translation block.
double tp_loss(const Articulation& model, const FitParameters& p, double weight, VecX* grad);

struct SeamValue {
  double value = 0.0;    //!< L_seam
  double max_gap = 0.0;  //!< largest |g_s| / l
};

//! L_seam at state; when world_bar (#nodes) is given adds weight * dL_seam/dworld to it.
SeamValue seam_loss(const Articulation& model, const ChainState& state, double weight,
                    std::vector<Mat34>* world_bar);

struct SdfLossOptions {
  double lambda_penetration = 1000.0;  //!< push-out weight
  double lambda_contact = 1000.0;      //!< pull-to-contact weight
};

struct SdfLossValue {
  double value = 0.0;     //!< unweighted L_SDF
  double weighted = 0.0;  //!< with the weight of the active branch
  bool pulling = false;   //!< every psi > 0: the min term is active
  int penetrating = 0;    //!< vertices with psi < 0
};

//! L_SDF from already looked-up distances: psi[i] of the posed point y[i] of vertex ids[i]
//! (ids null = vertex i). Shared by sdf_loss and the fit objective's culled lookups, so both
//! reduce (min / penetration sum, ties to the lowest index) and differentiate identically.
//! A non-finite psi gives a NaN value so the fit stops instead of ignoring a broken field.
SdfLossValue sdf_loss_from_values(const Articulation& model, const SdfField& sdf,
                                  const SdfLossOptions& options, const std::vector<Vec3>& y,
                                  const std::vector<double>& psi, const std::vector<int>* ids,
                                  std::vector<Mat34>* slot_bar);

//! L_SDF over all posed vertices state.y (must hold #V points). psi is scratch (#V).
SdfLossValue sdf_loss(const Articulation& model, const ChainState& state, const SdfField& sdf,
                      const SdfLossOptions& options, std::vector<double>& psi,
                      std::vector<Mat34>* slot_bar);

}  // namespace a3syn
