#include "a3syn/render/layers.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <string>

#include "a3syn/core/errors.h"
#include "a3syn/core/parallel.h"
#include "a3syn/core/solid_angle.h"

namespace a3syn {

std::vector<std::uint8_t> vertex_visibility(const std::vector<Vec3>& vertices,
                                            const RasterBuffers& buffers, const Camera& camera,
                                            const VisibilityOptions& options) {
  if (buffers.width != camera.width || buffers.height != camera.height)
    throw InvalidInput("vertex visibility: buffers and camera sizes differ");
  std::vector<std::uint8_t> out(vertices.size(), 0);
  const int r = std::max(0, options.window);
  parallel_for(
      vertices.size(),
      [&](std::size_t b, std::size_t e) {
        for (std::size_t v = b; v < e; ++v) {
          double z = 0;
          const Vec2 uv = project(camera, vertices[v], &z);
          if (!(z > camera.near) || !uv.allFinite()) continue;
          const int px = static_cast<int>(std::floor(uv.x())),
                    py = static_cast<int>(std::floor(uv.y()));
          if (px < 0 || py < 0 || px >= buffers.width || py >= buffers.height) continue;
          float farthest = 0;
          for (int y = std::max(0, py - r); y <= std::min(buffers.height - 1, py + r); ++y)
            for (int x = std::max(0, px - r); x <= std::min(buffers.width - 1, px + r); ++x)
              farthest = std::max(farthest, buffers.depth[buffers.index(x, y)]);
          out[v] = z <= farthest * (1.0 + options.relative_tolerance) ? 1 : 0;
        }
      },
      1024);
  return out;
}

Image mesh_mask(const RasterBuffers& buffers, int mesh) {
  Image mask(buffers.width, buffers.height, 1);
  for (std::size_t i = 0; i < buffers.pixel_count(); ++i)
    mask.data[i] = buffers.mesh_id[i] == mesh ? 255 : 0;
  return mask;
}

Image depth_preview(const RasterBuffers& buffers) {
  float lo = std::numeric_limits<float>::infinity(), hi = 0;
  for (float d : buffers.depth)
    if (std::isfinite(d)) lo = std::min(lo, d), hi = std::max(hi, d);
  Image img(buffers.width, buffers.height, 1);
  for (std::size_t i = 0; i < buffers.pixel_count(); ++i) {
    const float d = buffers.depth[i];
    if (!std::isfinite(d)) continue;
    const double t = hi > lo ? (d - lo) / (hi - lo) : 0.0;
    img.data[i] = static_cast<std::uint8_t>(std::lround(255.0 - 215.0 * t));  // 255 near .. 40 far
  }
  return img;
}

double winding_number(const TriangleMesh& mesh, const Vec3& p) {
  double total = 0;
  for (const Vec3i& f : mesh.triangles)
    total += triangle_solid_angle(p, mesh.vertices[f[0]], mesh.vertices[f[1]], mesh.vertices[f[2]]);
  return std::abs(total) / (4.0 * std::numbers::pi);
}

ObjectLayers render_layers(const TriangleMesh& object, const TriangleMesh* scene,
                           const Camera& camera, const LayerOptions& options) {
  if (object.triangles.empty() || object.vertices.empty())
    throw InvalidInput("render: the object mesh is empty (no triangles)");
  if (camera.width <= 0 || camera.height <= 0)
    throw InvalidInput("render size must be positive, got " + std::to_string(camera.width) + "x" +
                       std::to_string(camera.height));
  if (scene && scene->triangles.empty())
    throw InvalidInput("render: the scene mesh is empty (no triangles)");
  const Vec3 eye = camera.position();
  if (winding_number(object, eye) > 0.5) {
    throw InvalidInput("render: the camera at (" + std::to_string(eye.x()) + ", " +
                       std::to_string(eye.y()) + ", " + std::to_string(eye.z()) +
                       ") is inside the object");
  }
  ObjectLayers out;
  const RasterBuffers alone = rasterize({&object}, camera);
  out.object_mask = mesh_mask(alone, 0);
  std::vector<const TriangleMesh*> meshes{&object};
  if (scene) meshes.push_back(scene);
  out.buffers = meshes.size() == 1 ? alone : rasterize(meshes, camera);
  out.visible_mask = mesh_mask(out.buffers, 0);
  for (std::size_t i = 0; i < out.buffers.pixel_count(); ++i) {
    out.object_pixels += out.object_mask.data[i] != 0;
    out.visible_pixels += out.visible_mask.data[i] != 0;
  }
  if (options.vertex_visibility)
    out.vertex_visible =
        vertex_visibility(object.vertices, out.buffers, camera, options.visibility);
  if (options.rgb) {
    if (options.supersample == 1)
      out.rgb = encode_srgb_image(shade_linear(out.buffers, meshes, camera, options.shade),
                                  camera.width, camera.height);
    else
      out.rgb = render_rgb(meshes, camera, options.shade, options.supersample);
  }
  return out;
}

}  // namespace a3syn
