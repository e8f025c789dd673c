#pragma once
// One view of a posed object in the scene with what both stages read from it: the layers
// (RGB, masks, vertex visibility) and every vertex's pixel.
#include <vector>

#include "a3syn/pipeline/proposal_source.h"
#include "a3syn/render/layers.h"

namespace a3syn {

struct ViewRender {
  ObjectLayers layers;
  std::vector<Vec2> pixels;  //!< #V projections (core/camera.h project)
};

//! \param scene may be null  \param shade the RGB layer's shading (geometry ignores it)
ViewRender render_view(const TriangleMesh& object, const TriangleMesh* scene, const Camera& camera,
                       int supersample = 2, const ShadeOptions& shade = {});

//! The proposal a rendering source makes of a known object: its RGB image and exact vertex
//! pixels in every requested view.
//! \param shading per view, its shading; empty = the default shading in every view
Proposal render_proposal(const TriangleMesh& object, const TriangleMesh* scene,
                         const std::vector<ProposalView>& views, std::uint64_t seed,
                         int supersample = 2, const std::vector<ShadeOptions>& shading = {});

}  // namespace a3syn
