#pragma once
// The cases bench's corruptions as wrappers around the pipeline's interfaces, so the
// pipeline runs unchanged on matches that fail the way real feature matching fails
// (docs/benchmark.md): CorruptedCorrespondence (outliers, jitter, limb swaps) wraps a
// Correspondence, MirroringProposalSource (views turned head-to-tail) wraps a ProposalSource.
#include <cstdint>
#include <random>

#include "a3syn/optim/articulation.h"
#include "a3syn/pipeline/correspondence.h"

namespace a3syn {

struct MatchCorruption {
  double outliers = 0.0;      //!< fraction of matches moved to random object pixels
  double jitter_px = 0.0;     //!< Gaussian sigma in pixels on every match
  double swap_limbs = 0.0;    //!< per view, probability of each left/right pair being swapped
  double mirror_views = 0.0;  //!< probability of each stage-2 proposal view being mirrored
  std::uint64_t seed = 0;
  bool any() const { return outliers > 0 || jitter_px > 0 || swap_limbs > 0 || mirror_views > 0; }
  //! Short label ("exact", "outliers 0.2", ...).
  std::string label() const;
};

class CorruptedCorrespondence : public Correspondence {
 public:
  //! Keeps references to inner and model. Bone names come from asset's nodes.
  CorruptedCorrespondence(Correspondence& inner, const RiggedAsset& asset,
                          const Articulation& model, const MatchCorruption& corruption);
  std::string name() const override { return inner_.name() + "+corrupted"; }
  std::vector<VertexMatch> match(const CorrespondenceInput& input) override;
  int swapped_pairs() const { return swapped_; }

 private:
  Correspondence& inner_;
  const Articulation& model_;
  MatchCorruption c_;
  std::vector<int> partner_;
  std::mt19937 rng_;
  int swapped_ = 0;
};

class MirroringProposalSource : public ProposalSource {
 public:
  //! Keeps a reference to inner. The head-to-tail axis is the longer horizontal side of the
  //! rest pose's box (the recovery experiment's rule).
  MirroringProposalSource(ProposalSource& inner, const Articulation& model, double fraction,
                          std::uint64_t seed);
  std::string name() const override { return inner_.name(); }
  nlohmann::json settings() const override;
  //! Stage-2 views only: stage 1's one view is what the verifier judges, and a mirrored
  //! single view cannot be told from a turned object without a second one.
  std::vector<Proposal> propose(const ProposalRequest& request) override;
  void accept(const nlohmann::json& info) override { inner_.accept(info); }
  bool makes_more() const override { return inner_.makes_more(); }
  int mirrored_views() const { return mirrored_; }

 private:
  ProposalSource& inner_;
  std::vector<double> along_;
  double fraction_;
  std::uint64_t seed_;
  int mirrored_ = 0;
};

}  // namespace a3syn
