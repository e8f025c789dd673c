#pragma once
// The camera ring around an object and the views each stage takes from it (DESIGN.md 5), in
// one call: what `render --ring` reports and what the pipeline renders.
#include <cstdint>
#include <vector>

#include "a3syn/render/camera_ring.h"
#include "a3syn/render/view_selection.h"

namespace a3syn {

struct RingChoice {
  BoundingSphere sphere;
  std::vector<RingView> views;
  std::vector<ViewStats> stats;  //!< per view
  int stage1 = -1;               //!< choose_stage1_view
  std::vector<int> stage2;       //!< choose_stage2_views, in draw order
};

//! Ring around the object's bounding sphere, visibility of every view with the scene (may be
//! null), and both stages' choices. InvalidInput as view_stats and choose_stage1_view.
RingChoice choose_ring_views(const TriangleMesh& object, const TriangleMesh* scene,
                             const RingOptions& ring = {}, const Stage1Options& stage1 = {},
                             int stage2_count = 4, std::uint64_t seed = 0);

}  // namespace a3syn
