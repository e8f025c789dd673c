#include "a3syn/bench/corrupted_services.h"

#include "a3syn/bench/match_corruption.h"
#include "a3syn/core/bounding_box.h"
#include "a3syn/core/format.h"

namespace a3syn {

std::string MatchCorruption::label() const {
  std::string s;
  const auto add = [&](const char* name, double v) {
    if (v <= 0) return;
    s += format("%s%s %g", s.empty() ? "" : ", ", name, v);
  };
  add("outliers", outliers);
  add("jitter", jitter_px);
  add("swap-limbs", swap_limbs);
  add("mirror-views", mirror_views);
  return s.empty() ? "exact" : s;
}

CorruptedCorrespondence::CorruptedCorrespondence(Correspondence& inner, const RiggedAsset& asset,
                                                 const Articulation& model,
                                                 const MatchCorruption& c)
    : inner_(inner), model_(model), c_(c), rng_(static_cast<std::uint32_t>(c.seed * 7919 + 17)) {
  std::vector<std::string> names;
  for (int n : model.bone_node()) names.push_back(asset.nodes[n].name);
  partner_ = left_right_partners(names);
}

std::vector<VertexMatch> CorruptedCorrespondence::match(const CorrespondenceInput& in) {
  std::vector<VertexMatch> m = inner_.match(in);
  // Limb swaps first (they move whole bones), then jitter, then outliers on top.
  swapped_ += swap_limbs(m, model_.vertex_bone(), partner_, c_.swap_limbs, rng_);
  jitter_pixels(m, c_.jitter_px, rng_);
  if (c_.outliers > 0) {
    // Random object pixels: where the proposal shows the object (a wrong feature match
    // lands on the object, not on the sky).
    std::vector<Vec2> pool;
    if (in.proposal_vertices)
      for (std::size_t v = 0; v < in.proposal_vertices->pixel.size(); ++v)
        if (in.proposal_vertices->visible[v]) pool.push_back(in.proposal_vertices->pixel[v]);
    const int w = in.proposal ? in.proposal->width : 0, h = in.proposal ? in.proposal->height : 0;
    move_to_random_pixels(m, c_.outliers, w, h, pool, rng_);
  }
  return m;
}

MirroringProposalSource::MirroringProposalSource(ProposalSource& inner, const Articulation& model,
                                                 double fraction, std::uint64_t seed)
    : inner_(inner), fraction_(fraction), seed_(seed) {
  ChainState st;
  chain_forward_matrices(model, rest_parameters(model, Similarity{}), st);
  chain_forward_vertices(model, st);
  const Vec3 size = bounding_box(st.y).size();
  const int axis = size.x() >= size.z() ? 0 : 2;
  for (const Vec3& y : st.y) along_.push_back(y[axis]);
}

nlohmann::json MirroringProposalSource::settings() const {
  nlohmann::json s = inner_.settings();
  s["mirror_views"] = fraction_;
  return s;
}

std::vector<Proposal> MirroringProposalSource::propose(const ProposalRequest& r) {
  std::vector<Proposal> out = inner_.propose(r);
  if (r.stage != 2 || fraction_ <= 0) return out;
  for (Proposal& p : out) {
    // Seeded by the request, so a resumed run draws the same views.
    std::mt19937 rng(
        static_cast<std::uint32_t>(seed_ * 1000003u + p.seed * 131u + r.round * 7u + r.attempt));
    std::uniform_real_distribution<double> uni(0.0, 1.0);
    std::string which;
    for (std::size_t k = 0; k < p.vertices.size(); ++k)
      if (uni(rng) < fraction_ && mirror_head_to_tail(p.vertices[k], along_)) {
        ++mirrored_;
        which += (which.empty() ? "" : ",") + std::to_string(k);
      }
    if (!which.empty()) {
      p.note += "; views " + which + " mirrored head-to-tail";
      p.info["mirrored_views"] = which;
    }
  }
  return out;
}

}  // namespace a3syn
