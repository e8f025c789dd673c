#include "a3syn/pipeline/correspondence.h"

#include "a3syn/core/errors.h"

namespace a3syn {

std::vector<std::vector<VertexMatch>> Correspondence::match_views(
    const std::vector<CorrespondenceInput>& inputs) {
  std::vector<std::vector<VertexMatch>> out;
  out.reserve(inputs.size());
  for (const CorrespondenceInput& in : inputs) out.push_back(match(in));
  return out;
}

std::vector<VertexMatch> IdsCorrespondence::match(const CorrespondenceInput& in) {
  if (!in.proposal_vertices || in.proposal_vertices->pixel.empty())
    throw InvalidInput(
        "the 'ids' correspondence needs a proposal source that renders the object itself (clip, "
        "oracle); this source gives images only");
  if (!in.render_visible) throw InvalidInput("ids correspondence: no render visibility given");
  const VertexPixels& p = *in.proposal_vertices;
  const std::vector<std::uint8_t>& seen = *in.render_visible;
  if (p.pixel.size() != seen.size() || p.visible.size() != seen.size())
    throw InvalidInput("ids correspondence: the proposal has " + std::to_string(p.pixel.size()) +
                       " vertices, our render " + std::to_string(seen.size()));
  std::vector<VertexMatch> out;
  for (std::size_t v = 0; v < seen.size(); ++v)
    if (seen[v] && p.visible[v]) out.push_back({static_cast<int>(v), p.pixel[v], 1.0, -1});
  return out;
}

}  // namespace a3syn
