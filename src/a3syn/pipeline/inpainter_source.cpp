#include "a3syn/pipeline/inpainter_source.h"

#include "a3syn/core/errors.h"
#include "a3syn/render/grid.h"

namespace a3syn {
namespace {

std::array<Image, 4> four(const std::vector<ProposalView>& views, bool masks) {
  std::array<Image, 4> out;
  for (int k = 0; k < 4; ++k) out[k] = masks ? views[k].mask : views[k].render;
  return out;
}

}  // namespace

std::vector<Proposal> InpainterProposalSource::propose(const ProposalRequest& r) {
  if (r.views.empty()) throw InvalidInput("proposal request without views");
  if (r.stage == 2 && r.views.size() != 4)
    throw InvalidInput("stage 2 tiles exactly 4 views 2x2, got " + std::to_string(r.views.size()));
  if (r.stage == 1 && r.views.size() != 1)
    throw InvalidInput("stage 1 inpaints one view, got " + std::to_string(r.views.size()));
  InpaintRequest q;
  q.stage = r.stage;
  q.round = r.round;
  q.prompt = r.prompt;
  q.denoise = r.strength;
  q.image = r.stage == 2 ? tile_2x2(four(r.views, false)) : r.views[0].render;
  q.mask = r.stage == 2 ? tile_2x2(four(r.views, true)) : r.views[0].mask;
  std::vector<Proposal> out;
  for (std::uint64_t seed : r.seeds) {
    q.seed = seed;
    q.count = 1;
    std::vector<Image> got = inpainter_.inpaint(q);
    const std::string who = inpainter_.describe();
    if (got.size() != 1)
      throw BackendError(who, 0, "asked for 1 image, got " + std::to_string(got.size()));
    const Image& img = got[0];
    if (img.width != q.image.width || img.height != q.image.height)
      throw BackendError(who, 0,
                         "answered a " + std::to_string(img.width) + "x" +
                             std::to_string(img.height) + " image for a " +
                             std::to_string(q.image.width) + "x" + std::to_string(q.image.height) +
                             " request");
    Proposal p;
    p.seed = seed;
    if (r.stage == 2) {
      for (Image& tile : untile_2x2(to_rgb(img))) p.images.push_back(std::move(tile));
    } else {
      p.images.push_back(to_rgb(img));
    }
    p.note = who + " seed " + std::to_string(seed);
    p.info = {{"seed", seed}};
    out.push_back(std::move(p));
  }
  return out;
}

}  // namespace a3syn
