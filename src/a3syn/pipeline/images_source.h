#pragma once
// The proposal source `images` (issue 13 item 5): proposal images a person made elsewhere (any
// generator, a retouched render, a photo), read from a folder. Each is named after the view
// file the pipeline wrote, `_render` replaced by `_proposal`:
//   views/stage1_render.png        -> DIR/stage1_proposal.png
//   views/stage2_r1_v0_render.png  -> DIR/stage2_r1_v0_proposal.png
// A re-proposal (the verifier said no, nothing matched, no stage-2 view passed epsilon) asks
// for a new file with the proposal or attempt number: stage1_proposal_1.png,
// stage2_r1_v0_proposal_a1.png. When a file is missing the source throws ProposalsPending
// naming every file of the request; rerunning the same command (with --resume) goes on.
#include <filesystem>

#include "a3syn/pipeline/proposal_source.h"

namespace a3syn {

//! The view file the pipeline writes for view k of a request (relative to the run folder).
std::string view_render_name(const ProposalRequest& request, std::size_t k);
//! The file name awaited for view k of a request.
std::string proposal_image_name(const ProposalRequest& request, std::size_t k);

class ImagesProposalSource : public ProposalSource {
 public:
  //! InvalidInput when dir exists and is not a folder (a missing folder is only waited for).
  explicit ImagesProposalSource(std::filesystem::path dir);
  std::string name() const override { return "images"; }
  nlohmann::json settings() const override { return {{"dir", dir_.string()}}; }
  //! The same images for every seed of a request (a person made one per view). InvalidInput
  //! for an image that is not a PNG of the view's size; ProposalsPending while any is missing.
  std::vector<Proposal> propose(const ProposalRequest& request) override;
  //! A person makes every image: stage 1 waits for one candidate, not several.
  bool makes_more() const override { return false; }

 private:
  std::filesystem::path dir_;
};

}  // namespace a3syn
