#include "a3syn/pipeline/view_render.h"

namespace a3syn {

ViewRender render_view(const TriangleMesh& object, const TriangleMesh* scene, const Camera& camera,
                       int supersample) {
  LayerOptions o;
  o.supersample = supersample;
  ViewRender r;
  r.layers = render_layers(object, scene, camera, o);
  r.pixels.resize(object.vertices.size());
  for (std::size_t v = 0; v < object.vertices.size(); ++v)
    r.pixels[v] = project(camera, object.vertices[v]);
  return r;
}

Proposal render_proposal(const TriangleMesh& object, const TriangleMesh* scene,
                         const std::vector<ProposalView>& views, std::uint64_t seed,
                         int supersample) {
  Proposal p;
  p.seed = seed;
  for (const ProposalView& v : views) {
    ViewRender r = render_view(object, scene, v.camera, supersample);
    p.images.push_back(std::move(r.layers.rgb));
    p.vertices.push_back({std::move(r.pixels), std::move(r.layers.vertex_visible)});
  }
  return p;
}

}  // namespace a3syn
