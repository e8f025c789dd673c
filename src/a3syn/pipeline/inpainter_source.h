#pragma once
// Proposals from any Inpainter (model_backends.h): stage 1 inpaints the chosen view inside the
// dilated mask; stage 2 tiles the four views 2x2 (the grid prior), denoises the tile partially
// with strength gamma, and cuts it apart again. Images only: no vertex pixels.
#include "a3syn/pipeline/model_backends.h"
#include "a3syn/pipeline/proposal_source.h"

namespace a3syn {

class InpainterProposalSource : public ProposalSource {
 public:
  //! Keeps a reference: inpainter must outlive the source.
  explicit InpainterProposalSource(Inpainter& inpainter) : inpainter_(inpainter) {}
  std::string name() const override { return "inpainter"; }
  nlohmann::json settings() const override { return {{"backend", inpainter_.describe()}}; }
  //! InvalidInput for a stage-2 request without exactly four views; BackendError when the
  //! model fails or answers another number or size of images.
  std::vector<Proposal> propose(const ProposalRequest& request) override;

 private:
  Inpainter& inpainter_;
};

}  // namespace a3syn
