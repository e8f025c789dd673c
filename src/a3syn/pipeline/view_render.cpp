#include "a3syn/pipeline/view_render.h"

#include <string>

#include "a3syn/core/errors.h"

namespace a3syn {

ViewRender render_view(const TriangleMesh& object, const TriangleMesh* scene, const Camera& camera,
                       int supersample, const ShadeOptions& shade) {
  LayerOptions o;
  o.supersample = supersample;
  o.shade = shade;
  ViewRender r;
  r.layers = render_layers(object, scene, camera, o);
  r.pixels.resize(object.vertices.size());
  for (std::size_t v = 0; v < object.vertices.size(); ++v)
    r.pixels[v] = project(camera, object.vertices[v]);
  return r;
}

Proposal render_proposal(const TriangleMesh& object, const TriangleMesh* scene,
                         const std::vector<ProposalView>& views, std::uint64_t seed,
                         int supersample, const std::vector<ShadeOptions>& shading) {
  if (!shading.empty() && shading.size() != views.size())
    throw InvalidInput("render_proposal: " + std::to_string(shading.size()) + " shadings for " +
                       std::to_string(views.size()) + " views");
  Proposal p;
  p.seed = seed;
  for (std::size_t k = 0; k < views.size(); ++k) {
    const ProposalView& v = views[k];
    ViewRender r = render_view(object, scene, v.camera, supersample,
                               shading.empty() ? ShadeOptions{} : shading[k]);
    p.images.push_back(std::move(r.layers.rgb));
    p.vertices.push_back({std::move(r.pixels), std::move(r.layers.vertex_visible)});
  }
  return p;
}

}  // namespace a3syn
