#pragma once
// The proposal source `oracle`: renders a given target pose (a benchmark case's target clip,
// time and placement) into the requested views, with exact vertex pixels. For measuring the
// solver against known answers; the only code path that reads a case's target. Relit
// (`a3syn bench cases --relight`), each view is shaded under its own light, background and
// object tint (render/relight.h), so the images stop matching our renders pixel for pixel
// while the vertex pixels stay exact.
#include <cstdint>
#include <optional>

#include "a3syn/asset/triangle_mesh.h"
#include "a3syn/pipeline/cases.h"
#include "a3syn/pipeline/proposal_source.h"
#include "a3syn/render/relight.h"

namespace a3syn {

struct OracleRelight {
  RelightOptions ranges;
  //! Mixed with the request's stage, round, attempt, the proposal's seed and the view.
  std::uint64_t seed = 0;
};

class OracleProposalSource : public ProposalSource {
 public:
  //! Keeps a reference to scene. InvalidInput for an unknown clip.
  OracleProposalSource(const RiggedAsset& asset, const TriangleMesh& scene,
                       const CaseTarget& target, int supersample = 2,
                       std::optional<OracleRelight> relight = std::nullopt);
  std::string name() const override { return "oracle"; }
  nlohmann::json settings() const override;
  std::vector<Proposal> propose(const ProposalRequest& request) override;

 private:
  const TriangleMesh& scene_;
  CaseTarget target_;
  TriangleMesh object_;
  int supersample_;
  std::optional<OracleRelight> relight_;
};

}  // namespace a3syn
