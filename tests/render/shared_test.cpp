// Acceptance checks on the shared scenes and rigs (skip without ../shared): rasterized ids and
// depth against ray casting through the scene module's BVH, and renders that look right.
#include <gtest/gtest.h>

#include <cmath>
#include <nlohmann/json.hpp>
#include <set>
#include <tuple>

#include "a3syn/asset/load.h"
#include "a3syn/core/file_io.h"
#include "a3syn/core/parallel.h"
#include "a3syn/render/camera_ring.h"
#include "a3syn/render/layers.h"
#include "a3syn/rig/clip_sampling.h"
#include "a3syn/rig/forward_kinematics.h"
#include "a3syn/rig/lbs.h"
#include "a3syn/rig/posed_asset.h"
#include "a3syn/scene/bvh.h"
#include "a3syn/scene/scene_mesh.h"
#include "support/sanitized.h"
#include "support/shared_data.h"

namespace a3syn {
namespace {

TriangleMesh posed(const std::filesystem::path& path, const std::string& clip, double time,
                   const Similarity& place) {
  const RiggedAsset asset = load_asset(path);
  const SkinningData data = prepare_skinning(asset);
  const RigState state = clip.empty() ? rest_state(asset) : sample_clip(asset, clip, time);
  Pose pose;
  pose.global = place;
  return posed_triangle_mesh(asset, data,
                             skin_asset(asset, data, topological_order(asset), state, pose));
}

Similarity placement_of(const nlohmann::json& p) {
  return Similarity::from_yaw(
      p["scale"].get<double>(), p["yaw_deg"].get<double>(),
      Vec3(p["translation"][0].get<double>(), p["translation"][1].get<double>(),
           p["translation"][2].get<double>()));
}

struct Agreement {
  long long pixels = 0, agree = 0, hits = 0;
  double worst_depth = 0;
};

// Ids and depth of the rasterizer against the BVH's first hit along each pixel-centre ray.
Agreement compare_with_bvh(const TriangleMesh& object, const TriangleMesh& scene,
                           const Camera& cam) {
  TriangleMesh both = object;
  append_mesh(both, scene);
  const TriangleBvh bvh(both.vertices, both.triangles);
  const RasterBuffers b = rasterize({&object, &scene}, cam);
  const int nobj = static_cast<int>(object.triangle_count());
  std::vector<Agreement> rows(cam.height);
  parallel_for(static_cast<std::size_t>(cam.height), [&](std::size_t yb, std::size_t ye) {
    for (std::size_t y = yb; y < ye; ++y) {
      Agreement& r = rows[y];
      for (int x = 0; x < cam.width; ++x) {
        // pixel_ray is scaled so the ray parameter is the depth along -Z.
        const TriangleBvh::RayHit hit =
            bvh.intersect_ray(cam.position(), pixel_ray(cam, x + 0.5, y + 0.5), cam.near);
        int mesh = -1, tri = -1;
        if (hit.triangle >= 0) {
          mesh = hit.triangle < nobj ? 0 : 1;
          tri = hit.triangle < nobj ? hit.triangle : hit.triangle - nobj;
        }
        const std::size_t i = b.index(x, static_cast<int>(y));
        ++r.pixels;
        r.hits += mesh >= 0;
        if (mesh == b.mesh_id[i] && tri == b.triangle_id[i]) {
          ++r.agree;
          if (mesh >= 0)
            r.worst_depth = std::max(r.worst_depth, std::abs(b.depth[i] - hit.t) / hit.t);
        }
      }
    }
  });
  Agreement a;
  for (const Agreement& r : rows) {
    a.pixels += r.pixels;
    a.agree += r.agree;
    a.hits += r.hits;
    a.worst_depth = std::max(a.worst_depth, r.worst_depth);
  }
  return a;
}

TEST(SharedScenes, TriangleIdsAgreeWithBvhRayCasting) {
  A3SYN_REQUIRE_SHARED();
  const auto dir = test::shared_dir();
  const nlohmann::json cases = read_json_file(dir / "benchmark" / "cases.json");
  // One case per scene (target pose), and rooftop (no case) with the shiba on top of it.
  std::vector<std::tuple<std::string, std::string, std::string, double, Similarity>> jobs;
  std::set<std::string> scenes;
  for (const auto& c : cases["cases"]) {
    if (!scenes.insert(c["scene"].get<std::string>()).second) continue;
    jobs.emplace_back(c["object"], c["scene"], c["target"]["clip"],
                      c["target"]["time"].get<double>(), placement_of(c["target"]));
  }
  {
    const TriangleMesh roof = load_scene_mesh(dir / "assets/scenes/rooftop.glb");
    const BoundingSphere s = bounding_sphere(roof.vertices);
    jobs.emplace_back("assets/rigs/ShibaInu.glb", "assets/scenes/rooftop.glb", "Walk", 0.3,
                      Similarity::from_yaw(0.2, 20, s.center));
  }
  EXPECT_EQ(jobs.size(), 8u);
  for (const auto& [obj, scn, clip, time, place] : jobs) {
    const TriangleMesh object = posed(dir / obj, clip, time, place);
    const TriangleMesh scene = load_scene_mesh(dir / scn);
    RingOptions ring;
    ring.width = ring.height = 160;
    const std::vector<RingView> views = camera_ring(bounding_sphere(object.vertices), ring);
    Agreement total;
    // Sanitized (CI's ASan build) the BVH reference is the slow part: two views of four.
    const std::vector<int> picked =
        test::kSanitized ? std::vector<int>{3, 58} : std::vector<int>{3, 31, 58, 86};
    for (int v : picked) {
      const Agreement a = compare_with_bvh(object, scene, views[v].camera);
      total.pixels += a.pixels;
      total.agree += a.agree;
      total.hits += a.hits;
      total.worst_depth = std::max(total.worst_depth, a.worst_depth);
    }
    const double rate = static_cast<double>(total.agree) / total.pixels;
    EXPECT_GE(rate, 0.995) << obj << " in " << scn;
    EXPECT_LT(total.worst_depth, 1e-4) << obj << " in " << scn;
    EXPECT_GT(total.hits, total.pixels / 4) << obj << " in " << scn;
    std::printf("  %-28s %-28s agreement %.6f  worst depth %.2e  hit pixels %.2f\n", obj.c_str(),
                scn.c_str(), rate, total.worst_depth,
                static_cast<double>(total.hits) / total.pixels);
  }
}

TEST(SharedRigs, RendersAreTexturedAndUpright) {
  A3SYN_REQUIRE_SHARED();
  // The shiba from the front-left: fur (orange, red > green > blue) covers most of the body,
  // and the image is upright: its feet (lowest vertices) project below its back.
  const TriangleMesh shiba =
      posed(test::shared_dir() / "assets/rigs/ShibaInu.glb", "", 0, Similarity());
  const BoundingSphere s = bounding_sphere(shiba.vertices);
  RingOptions ring;
  ring.width = ring.height = 256;
  const Camera cam = orbit_camera(s, 30, 20, fitting_distance(s, ring), ring);
  LayerOptions opt;
  const ObjectLayers l = render_layers(shiba, nullptr, cam, opt);
  long long orange = 0, object = 0;
  for (std::size_t i = 0; i < l.object_mask.data.size(); ++i) {
    if (!l.object_mask.data[i]) continue;
    ++object;
    const int r = l.rgb.data[3 * i], g = l.rgb.data[3 * i + 1], b = l.rgb.data[3 * i + 2];
    orange += r > g + 20 && g > b + 20;
  }
  EXPECT_GT(object, 5000);
  std::size_t low = 0, high = 0;
  for (std::size_t v = 0; v < shiba.vertices.size(); ++v) {
    if (shiba.vertices[v].y() < shiba.vertices[low].y()) low = v;
    if (shiba.vertices[v].y() > shiba.vertices[high].y()) high = v;
  }
  EXPECT_GT(project(cam, shiba.vertices[low]).y(), project(cam, shiba.vertices[high]).y() + 50);
  EXPECT_GT(orange, object / 4) << "orange fur pixels " << orange << " of " << object;
}

}  // namespace
}  // namespace a3syn
