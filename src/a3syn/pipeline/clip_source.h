#pragma once
// The offline proposal source `clip`: the asset's own clip that best fits the prompt
// (clip_choice.h), then the time in it and the yaw about the object's vertical axis that fit
// the scene best, rendered into whatever views the pipeline asks for. Scene fit, lower is
// better: penetration_weight * mean_v max(0, -psi_v) + |min_v psi_v| (metres), i.e. no
// penetration first, then touching. Many clips start and end near the rest pose, which
// fits any floor, so among the candidates whose scene fit is within scene_tolerance (times
// the object's bounding diagonal) of the best, the one farthest from the rest pose (mean
// vertex distance) ranks first: the clip's action where the scene allows it. Stage 1's
// proposal number n (ProposalRequest::proposal) is rank n; stage 2 renders the accepted one.
#include <map>

#include "a3syn/pipeline/clip_choice.h"
#include "a3syn/pipeline/proposal_source.h"
#include "a3syn/rig/lbs.h"
#include "a3syn/scene/scene_sdf.h"

namespace a3syn {

struct ClipSourceOptions {
  int time_samples = 24;  //!< times over the clip, both ends included
  int yaw_samples = 12;   //!< yaw offsets over a full turn, 0 first
  double penetration_weight = 10.0;
  double scene_tolerance = 0.02;
  int supersample = 2;
};

struct ClipCandidate {
  int rank = 0;
  double time = 0;
  double yaw_offset_deg = 0;
  double score = 0;
  double min_psi = 0;
  double mean_penetration = 0;
  double action = 0;  //!< mean vertex distance from the rest pose / bounding diagonal
};

class ClipProposalSource : public ProposalSource {
 public:
  //! Keeps references: asset, scene and sdf must outlive the source. \param placement the
  //! rest-pose drop the candidates turn about (around its bounding box's bottom centre).
  ClipProposalSource(const RiggedAsset& asset, const TriangleMesh& scene, const SceneSdf& sdf,
                     const Similarity& placement, const std::string& prompt,
                     const ClipSourceOptions& options = {});

  std::string name() const override { return "clip"; }
  nlohmann::json settings() const override;
  std::vector<Proposal> propose(const ProposalRequest& request) override;
  //! The proposal the pipeline kept (its info names the candidate).
  void accept(const nlohmann::json& info) override;

  const ClipPick& pick() const { return pick_; }
  const std::vector<ClipCandidate>& candidates() const { return candidates_; }
  //! The placed object of a candidate.
  TriangleMesh candidate_mesh(const ClipCandidate& c) const;
  //! What result.json records about a candidate: clip, time, yaw and why.
  nlohmann::json describe(const ClipCandidate& c) const;

 private:
  Similarity turned(double yaw_offset_deg) const;
  const RiggedAsset& asset_;
  const TriangleMesh& scene_;
  Similarity placement_;
  Vec3 pivot_;
  ClipSourceOptions options_;
  SkinningData data_;
  std::vector<int> order_;
  ClipPick pick_;
  std::vector<ClipCandidate> candidates_;
  //! The last render and what it showed: a stage-2 retry asks for the same candidate in the
  //! same views (only the seed differs, which a render ignores), so it is not drawn again.
  int last_rank_ = -1;
  std::vector<Camera> last_cameras_;
  Proposal last_;
  int accepted_ = 0;
};

}  // namespace a3syn
