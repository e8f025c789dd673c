#pragma once
// The proposal source `oracle`: renders a given target pose (a benchmark case's target clip,
// time and placement) into the requested views, with exact vertex pixels. For measuring the
// solver against known answers; the only code path that reads a case's target.
#include "a3syn/asset/triangle_mesh.h"
#include "a3syn/pipeline/cases.h"
#include "a3syn/pipeline/proposal_source.h"

namespace a3syn {

class OracleProposalSource : public ProposalSource {
 public:
  //! Keeps a reference to scene. InvalidInput for an unknown clip.
  OracleProposalSource(const RiggedAsset& asset, const TriangleMesh& scene,
                       const CaseTarget& target, int supersample = 2);
  std::string name() const override { return "oracle"; }
  nlohmann::json settings() const override;
  std::vector<Proposal> propose(const ProposalRequest& request) override;

 private:
  const TriangleMesh& scene_;
  CaseTarget target_;
  TriangleMesh object_;
  int supersample_;
};

}  // namespace a3syn
