#include "a3syn/pipeline/feature_correspondence.h"

#include <algorithm>
#include <cmath>

#include "a3syn/core/errors.h"
#include "a3syn/corr/kinematic_matching.h"

namespace a3syn {

FeatureCorrespondence::FeatureCorrespondence(std::unique_ptr<FeatureExtractor> extractor,
                                             FeatureMatchOptions options,
                                             std::unique_ptr<FeatureExtractor> rematch_extractor)
    : extractor_(std::move(extractor)),
      options_(options),
      rematch_extractor_(std::move(rematch_extractor)) {
  if (!extractor_) throw InvalidInput("feature correspondence: no feature extractor");
}

FeatureExtractor& FeatureCorrespondence::extractor_for(const CorrespondenceInput& in) const {
  const bool guided_rematch = in.rematch > 0 && options_.rematch_search_px > 0;
  return guided_rematch && rematch_extractor_ ? *rematch_extractor_ : *extractor_;
}

const Image* FeatureCorrespondence::checked_region(const CorrespondenceInput& in) const {
  const std::string who = name() + " correspondence: ";
  if (!in.render || !in.proposal || in.render->empty() || in.proposal->empty())
    throw InvalidInput(who + "needs our render and the proposal image");
  if (!in.render_pixels || !in.render_visible ||
      in.render_pixels->size() != in.render_visible->size())
    throw InvalidInput(who + "needs the render's vertex pixels and visibility");
  if (in.render->width != in.proposal->width || in.render->height != in.proposal->height)
    throw InvalidInput(who + "the proposal is " + std::to_string(in.proposal->width) + "x" +
                       std::to_string(in.proposal->height) + ", our render " +
                       std::to_string(in.render->width) + "x" + std::to_string(in.render->height));
  const Image* region = in.region && !in.region->empty() ? in.region : nullptr;
  if (region && (region->width != in.proposal->width || region->height != in.proposal->height))
    throw InvalidInput(who + "the object region's size differs from the images'");
  return region;
}

std::vector<VertexMatch> FeatureCorrespondence::match_maps(const CorrespondenceInput& in,
                                                           const Image* region,
                                                           const FeatureMap& ours,
                                                           const FeatureMap& theirs) const {
  std::vector<int> vertex;
  std::vector<Vec2> points;
  for (std::size_t v = 0; v < in.render_visible->size(); ++v)
    if ((*in.render_visible)[v]) {
      vertex.push_back(static_cast<int>(v));
      points.push_back((*in.render_pixels)[v]);
    }
  FeatureMatchOptions o = options_;
  if (in.rematch > 0 && o.rematch_search_px > 0)
    o.search_px =
        std::max(o.rematch_search_px * std::pow(o.rematch_shrink, in.rematch - 1), o.mutual_radius);
  std::vector<FeatureMatch> m = match_features(ours, points, theirs, region, o);
  if (o.kinematic_px > 0) {
    if (!in.skeleton || !in.vertex_bone || in.vertex_bone->size() != in.render_visible->size())
      throw InvalidInput(name() +
                         " correspondence: the kinematic repair needs the skeleton and every "
                         "vertex's bone");
    std::vector<int> point_bone;
    point_bone.reserve(vertex.size());
    for (const int v : vertex) point_bone.push_back((*in.vertex_bone)[static_cast<std::size_t>(v)]);
    m = kinematic_repair(ours, points, {point_bone, in.skeleton->parent}, theirs, region, o, m)
            .matches;
  }
  std::vector<VertexMatch> out;
  for (std::size_t k = 0; k < m.size(); ++k)
    if (m[k].kept) out.push_back({vertex[k], m[k].pixel, m[k].score, -1});
  return out;
}

std::vector<VertexMatch> FeatureCorrespondence::match(const CorrespondenceInput& in) {
  const Image* region = checked_region(in);
  // The same region normalises both images: it holds our object in the render and, by the
  // repaint contract, the proposed object in the proposal.
  FeatureExtractor& extractor = extractor_for(in);
  const FeatureMap ours = extractor.extract(*in.render, region);
  const FeatureMap theirs = extractor.extract(*in.proposal, region);
  return match_maps(in, region, ours, theirs);
}

std::vector<std::vector<VertexMatch>> FeatureCorrespondence::match_views(
    const std::vector<CorrespondenceInput>& inputs) {
  std::vector<const Image*> images, masks, regions;
  for (const CorrespondenceInput& in : inputs) regions.push_back(checked_region(in));
  if (inputs.empty()) return {};
  FeatureExtractor& extractor = extractor_for(inputs[0]);
  for (const CorrespondenceInput& in : inputs)
    if (&extractor_for(in) != &extractor) {  // views of mixed calls: each on its own
      std::vector<std::vector<VertexMatch>> out(inputs.size());
      for (std::size_t k = 0; k < inputs.size(); ++k) out[k] = match(inputs[k]);
      return out;
    }
  for (std::size_t k = 0; k < inputs.size(); ++k) {
    images.insert(images.end(), {inputs[k].render, inputs[k].proposal});
    masks.insert(masks.end(), {regions[k], regions[k]});
  }
  const std::vector<FeatureMap> maps = extractor.extract_batch(images, masks);
  if (maps.size() != images.size())
    throw InvalidInput(name() + " correspondence: the extractor gave " +
                       std::to_string(maps.size()) + " maps for " + std::to_string(images.size()) +
                       " images");
  std::vector<std::vector<VertexMatch>> out;
  for (std::size_t k = 0; k < inputs.size(); ++k)
    out.push_back(match_maps(inputs[k], regions[k], maps[2 * k], maps[2 * k + 1]));
  return out;
}

}  // namespace a3syn
