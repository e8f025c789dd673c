#include "a3syn/render/ring_choice.h"

namespace a3syn {

RingChoice choose_ring_views(const TriangleMesh& object, const TriangleMesh* scene,
                             const RingOptions& ring, const Stage1Options& stage1, int stage2_count,
                             std::uint64_t seed) {
  RingChoice c;
  c.sphere = bounding_sphere(object.vertices);
  c.views = camera_ring(c.sphere, ring);
  std::vector<Camera> cams;
  cams.reserve(c.views.size());
  for (const RingView& v : c.views) cams.push_back(v.camera);
  c.stats = view_stats(object, scene, cams);
  c.stage1 = choose_stage1_view(c.stats, stage1);
  c.stage2 = choose_stage2_views(c.stats, stage2_count, seed);
  return c;
}

}  // namespace a3syn
