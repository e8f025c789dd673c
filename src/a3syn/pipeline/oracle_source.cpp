#include "a3syn/pipeline/oracle_source.h"

#include "a3syn/pipeline/view_render.h"
#include "a3syn/rig/clip_sampling.h"
#include "a3syn/rig/posed_mesh.h"

namespace a3syn {

OracleProposalSource::OracleProposalSource(const RiggedAsset& asset, const TriangleMesh& scene,
                                           const CaseTarget& target, int supersample,
                                           std::optional<OracleRelight> relight)
    : scene_(scene), target_(target), supersample_(supersample), relight_(relight) {
  Pose pose;
  pose.global = target.placement;
  const RigState state =
      target.clip.empty() ? rest_state(asset) : sample_clip(asset, target.clip, target.time);
  object_ = posed_mesh(asset, state, pose);
}

nlohmann::json OracleProposalSource::settings() const {
  nlohmann::json s = {{"clip", target_.clip}, {"time", target_.time}};
  if (relight_) s["relight_seed"] = relight_->seed;
  return s;
}

std::vector<Proposal> OracleProposalSource::propose(const ProposalRequest& r) {
  std::vector<Proposal> out;
  for (std::uint64_t seed : r.seeds) {
    std::vector<ShadeOptions> shading;
    if (relight_)
      for (std::size_t k = 0; k < r.views.size(); ++k)
        shading.push_back(relit_shading(
            {}, relight_->ranges,
            mix_seed(relight_->seed,
                     {static_cast<std::uint64_t>(r.stage), static_cast<std::uint64_t>(r.round),
                      static_cast<std::uint64_t>(r.attempt), seed, k})));
    Proposal p = render_proposal(object_, &scene_, r.views, seed, supersample_, shading);
    p.info = settings();
    p.note = "target pose " + target_.clip + (relight_ ? ", relit" : "");
    out.push_back(std::move(p));
  }
  return out;
}

}  // namespace a3syn
