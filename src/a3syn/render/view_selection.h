#pragma once
// Which cameras the two stages use (DESIGN.md 5). Visibility of a view = visible object
// pixels (with the scene) / object pixels (object alone); occlusion = 1 - visibility. A view
// that does not see the object at all has visibility 0.
#include <cstdint>
#include <vector>

#include "a3syn/asset/triangle_mesh.h"
#include "a3syn/core/camera.h"
#include "a3syn/render/rasterizer.h"

namespace a3syn {

struct ViewStats {
  int object_pixels = 0;   //!< silhouette of the object alone
  int visible_pixels = 0;  //!< object pixels not hidden by the scene
  double visibility = 0;
  double occlusion = 1;
};

//! Stats from the object rendered alone and with the scene (object = mesh object_mesh).
ViewStats view_stats(const RasterBuffers& object_alone, const RasterBuffers& with_scene,
                     int object_mesh = 0);

//! Stats of every camera (rendered in parallel). scene may be null (visibility 1 wherever
//! the object shows). InvalidInput for an empty object or scene.
std::vector<ViewStats> view_stats(const TriangleMesh& object, const TriangleMesh* scene,
                                  const std::vector<Camera>& cameras);

struct Stage1Options {
  //! Views whose occlusion is within this of the least occluded view count as least occluded.
  double occlusion_tolerance = 0.02;
};

//! Stage-1 view. Rule: among the views that see the object, take those whose occlusion is
//! at most (least occlusion + tolerance); of these, the largest silhouette (object pixels
//! alone); ties go to the lower index. InvalidInput when no view sees the object.
int choose_stage1_view(const std::vector<ViewStats>& stats, const Stage1Options& options = {});

//! Stage-2 views: order by visibility (higher first, ties by index), keep the better half
//! (ceil(n/2)), drop views that do not see the object, then draw `count` of them without
//! replacement with a Mersenne Twister (mt19937_64) seeded by `seed` (the same on every
//! platform). Fewer when fewer remain. Indices into stats, in draw order.
std::vector<int> choose_stage2_views(const std::vector<ViewStats>& stats, int count = 4,
                                     std::uint64_t seed = 0);

}  // namespace a3syn
