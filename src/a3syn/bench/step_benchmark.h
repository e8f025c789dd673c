#pragma once
// The speed case of the fitting issue: one single-view step = LBS + projection + L_BC + L_RP
// + L_SDF + every gradient + the Adam update, with half of the vertices visible and a 64^3
// SDF grid (a floor through the feet), so the C++ step and the PyTorch anchor time the same work.
#include <memory>

#include "a3syn/optim/adam.h"
#include "a3syn/optim/objective.h"

namespace a3syn {

class StepBenchmark {
 public:
  //! \param visible_fraction share of the vertices given targets (every k-th vertex)
  //! \param dof degrees of freedom (default: the translations the rig's clips use)
  StepBenchmark(const RiggedAsset& asset, double visible_fraction = 0.5, int sdf_resolution = 64,
                const DegreesOfFreedomOptions& dof = {});
  //! One full step; returns the loss before the update.
  double step();

  int vertex_count() const { return static_cast<int>(model_->vertex_count()); }
  int visible_count() const { return visible_; }
  int bone_count() const { return model_->bone_count(); }
  int translated_count() const { return model_->translated_count(); }
  int cluster_count() const { return clusters_; }
  int penetrating() const { return penetrating_; }

 private:
  std::unique_ptr<Articulation> model_;
  std::unique_ptr<GridSdf> sdf_;
  std::unique_ptr<FitObjective> objective_;
  std::unique_ptr<Adam> adam_;
  VecX x_, grad_;
  int visible_ = 0, clusters_ = 0, penetrating_ = 0;
};

}  // namespace a3syn
