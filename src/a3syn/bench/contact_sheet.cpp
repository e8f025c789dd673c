#include "a3syn/bench/contact_sheet.h"

#include <cmath>
#include <numbers>

#include "a3syn/core/math.h"
#include "a3syn/pipeline/view_render.h"
#include "a3syn/render/camera_ring.h"

namespace a3syn {

Image contact_sheet(ProposalSource& target_source, const TriangleMesh& result,
                    const TriangleMesh& scene, const std::vector<Vec3>& target_vertices,
                    const Similarity& target_placement, int size) {
  std::vector<Vec3> both = target_vertices;
  both.insert(both.end(), result.vertices.begin(), result.vertices.end());
  const BoundingSphere sphere = bounding_sphere(both);
  RingOptions ring;
  ring.width = ring.height = size;
  // Azimuth 0 is the front of an unturned glTF model (+Z); turn with the target's yaw.
  const Vec3 front = rotation_from_axis_angle(target_placement.rotation) * Vec3::UnitZ();
  const double yaw = std::atan2(front.x(), front.z()) * 180.0 / std::numbers::pi;
  const double d = fitting_distance(sphere, ring);
  const std::vector<std::pair<double, double>> angles = {{yaw + 90.0, 15.0}, {yaw + 35.0, 35.0}};
  std::vector<ProposalView> views;
  for (const auto& [az, el] : angles) {
    ProposalView v;
    v.camera = orbit_camera(sphere, az, el, d, ring);
    views.push_back(v);
  }
  ProposalRequest req;
  req.stage = 1;
  req.views = views;
  req.seeds = {0};
  const std::vector<Proposal> target = target_source.propose(req);
  Image sheet(2 * size, static_cast<int>(views.size()) * size, 3, 255);
  for (std::size_t k = 0; k < views.size(); ++k) {
    paste(sheet, to_rgb(target.at(0).images.at(k)), 0, static_cast<int>(k) * size);
    paste(sheet, to_rgb(render_view(result, &scene, views[k].camera, 1).layers.rgb), size,
          static_cast<int>(k) * size);
  }
  return sheet;
}

}  // namespace a3syn
