#include "a3syn/render/view_selection.h"

#include <algorithm>
#include <numeric>
#include <random>
#include <string>

#include "a3syn/core/errors.h"
#include "a3syn/core/parallel.h"

namespace a3syn {

ViewStats view_stats(const RasterBuffers& alone, const RasterBuffers& with_scene, int object_mesh) {
  if (alone.pixel_count() != with_scene.pixel_count())
    throw InvalidInput("view stats: buffers of different sizes");
  ViewStats s;
  for (std::size_t i = 0; i < alone.pixel_count(); ++i) {
    s.object_pixels += alone.mesh_id[i] >= 0;
    s.visible_pixels += with_scene.mesh_id[i] == object_mesh;
  }
  s.visibility = s.object_pixels > 0
                     ? std::min(1.0, static_cast<double>(s.visible_pixels) / s.object_pixels)
                     : 0.0;
  s.occlusion = 1.0 - s.visibility;
  return s;
}

namespace {
// Smallest pixel rectangle holding every drawn pixel (empty when none is).
PixelWindow pixel_box(const RasterBuffers& b) {
  PixelWindow w{b.width, b.height, -1, -1};
  for (int y = 0; y < b.height; ++y)
    for (int x = 0; x < b.width; ++x)
      if (b.mesh_id[b.index(x, y)] >= 0) {
        w.x0 = std::min(w.x0, x);
        w.x1 = std::max(w.x1, x);
        w.y0 = std::min(w.y0, y);
        w.y1 = std::max(w.y1, y);
      }
  return w;
}
}  // namespace

std::vector<ViewStats> view_stats(const TriangleMesh& object, const TriangleMesh* scene,
                                  const std::vector<Camera>& cameras) {
  if (object.triangles.empty())
    throw InvalidInput("view stats: the object mesh is empty (no triangles)");
  if (scene && scene->triangles.empty())
    throw InvalidInput("view stats: the scene mesh is empty (no triangles)");
  std::vector<ViewStats> out(cameras.size());
  parallel_for(cameras.size(), [&](std::size_t b, std::size_t e) {
    for (std::size_t v = b; v < e; ++v) {
      const RasterBuffers alone = rasterize({&object}, cameras[v]);
      if (!scene) {
        out[v] = view_stats(alone, alone, 0);
        continue;
      }
      // Only object pixels are counted, so the scene is drawn only in the box around them:
      // the counts are those of the full render (rasterizer.h, RasterOptions::window), and
      // most of a large scene (a room) is dropped at triangle setup.
      RasterOptions only_object;
      only_object.window = pixel_box(alone);
      if (only_object.window->empty()) {
        out[v] = view_stats(alone, alone, 0);
        continue;
      }
      out[v] = view_stats(alone, rasterize({&object, scene}, cameras[v], only_object), 0);
    }
  });
  return out;
}

int choose_stage1_view(const std::vector<ViewStats>& stats, const Stage1Options& options) {
  double least = 2;
  for (const ViewStats& s : stats)
    if (s.object_pixels > 0) least = std::min(least, s.occlusion);
  if (least > 1)
    throw InvalidInput("no camera sees the object (" + std::to_string(stats.size()) + " views)");
  int best = -1;
  for (std::size_t i = 0; i < stats.size(); ++i) {
    const ViewStats& s = stats[i];
    if (s.object_pixels == 0 || s.occlusion > least + options.occlusion_tolerance) continue;
    if (best < 0 || s.object_pixels > stats[best].object_pixels) best = static_cast<int>(i);
  }
  return best;
}

std::vector<int> choose_stage2_views(const std::vector<ViewStats>& stats, int count,
                                     std::uint64_t seed) {
  if (count < 0) throw InvalidInput("stage-2 view count must not be negative");
  std::vector<int> order(stats.size());
  std::iota(order.begin(), order.end(), 0);
  std::stable_sort(order.begin(), order.end(),
                   [&](int a, int b) { return stats[a].visibility > stats[b].visibility; });
  order.resize((order.size() + 1) / 2);
  std::erase_if(order, [&](int i) { return stats[i].object_pixels == 0; });
  // Partial Fisher-Yates with raw generator output (std::uniform_int_distribution differs
  // between standard libraries; the modulo bias is negligible for 64-bit draws).
  std::mt19937_64 rng(seed);
  const int n = static_cast<int>(order.size());
  const int k = std::min(count, n);
  for (int i = 0; i < k; ++i) {
    const int j = i + static_cast<int>(rng() % static_cast<std::uint64_t>(n - i));
    std::swap(order[i], order[j]);
  }
  order.resize(k);
  return order;
}

}  // namespace a3syn
