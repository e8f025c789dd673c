#include "a3syn/pipeline/oracle_source.h"

#include "a3syn/pipeline/view_render.h"
#include "a3syn/rig/clip_sampling.h"
#include "a3syn/rig/posed_mesh.h"

namespace a3syn {

OracleProposalSource::OracleProposalSource(const RiggedAsset& asset, const TriangleMesh& scene,
                                           const CaseTarget& target, int supersample)
    : scene_(scene), target_(target), supersample_(supersample) {
  Pose pose;
  pose.global = target.placement;
  const RigState state =
      target.clip.empty() ? rest_state(asset) : sample_clip(asset, target.clip, target.time);
  object_ = posed_mesh(asset, state, pose);
}

nlohmann::json OracleProposalSource::settings() const {
  return {{"clip", target_.clip}, {"time", target_.time}};
}

std::vector<Proposal> OracleProposalSource::propose(const ProposalRequest& r) {
  std::vector<Proposal> out;
  for (std::uint64_t seed : r.seeds) {
    Proposal p = render_proposal(object_, &scene_, r.views, seed, supersample_);
    p.info = settings();
    p.note = "target pose " + target_.clip;
    out.push_back(std::move(p));
  }
  return out;
}

}  // namespace a3syn
