#include "a3syn/render/shading.h"

#include <algorithm>
#include <string>

#include "a3syn/core/errors.h"
#include "a3syn/core/parallel.h"
#include "a3syn/render/color.h"

namespace a3syn {

Vec3f surface_albedo(const TriangleMesh& mesh, int tri, const Vec3& b, const ShadeOptions& options) {
  const int mat = tri < static_cast<int>(mesh.triangle_material.size()) ? mesh.triangle_material[tri] : -1;
  const Vec3i& f = mesh.triangles[tri];
  Vec4f color = Vec4f(static_cast<float>(options.default_color.x()), static_cast<float>(options.default_color.y()),
                      static_cast<float>(options.default_color.z()), 1.0f);
  if (mat >= 0 && mat < static_cast<int>(mesh.materials.size())) {
    const Material& m = mesh.materials[mat];
    color = m.base_color_factor.cast<float>();
    const int tex = m.base_color_texture;
    if (tex >= 0 && tex < static_cast<int>(mesh.textures.size()) && mesh.uvs.size() == mesh.vertices.size()) {
      const Vec2 uv = b[0] * mesh.uvs[f[0]] + b[1] * mesh.uvs[f[1]] + b[2] * mesh.uvs[f[2]];
      color = color.cwiseProduct(sample_texture_linear(mesh.textures[tex], uv.x(), uv.y()));
    }
  }
  if (mesh.colors.size() == mesh.vertices.size())
    color = color.cwiseProduct((b[0] * mesh.colors[f[0]] + b[1] * mesh.colors[f[1]] + b[2] * mesh.colors[f[2]]).cast<float>());
  return color.head<3>();
}

std::vector<Vec3f> shade_linear(const RasterBuffers& buffers, const std::vector<const TriangleMesh*>& meshes,
                                const Camera& camera, const ShadeOptions& options) {
  if (buffers.width != camera.width || buffers.height != camera.height)
    throw InvalidInput("shading: buffers are " + std::to_string(buffers.width) + "x" + std::to_string(buffers.height) +
                       " but the camera is " + std::to_string(camera.width) + "x" + std::to_string(camera.height));
  const Vec3f background(srgb8_to_linear(options.background[0]), srgb8_to_linear(options.background[1]),
                         srgb8_to_linear(options.background[2]));
  Vec3 light = options.light_direction;
  if (!(light.norm() > 0)) throw InvalidInput("shading: light direction must not be zero");
  light.normalize();
  std::vector<Vec3f> out(buffers.pixel_count(), background);
  const int W = buffers.width;
  parallel_for(static_cast<std::size_t>(buffers.height), [&](std::size_t yb, std::size_t ye) {
    for (std::size_t y = yb; y < ye; ++y)
      for (int x = 0; x < W; ++x) {
        const std::size_t i = buffers.index(x, static_cast<int>(y));
        const int m = buffers.mesh_id[i];
        if (m < 0) continue;
        const TriangleMesh& mesh = *meshes[m];
        const int t = buffers.triangle_id[i];
        Vec3 b;
        if (!ray_barycentrics(mesh, t, camera, x + 0.5, y + 0.5, b)) b = Vec3::Constant(1.0 / 3);
        const Vec3i& f = mesh.triangles[t];
        // Face normal in camera space, turned to face the camera (the camera sits at the
        // origin, the surface point is at p, so the viewer direction is -p).
        const Vec3 a = camera.to_camera(mesh.vertices[f[0]]);
        Vec3 n = (camera.to_camera(mesh.vertices[f[1]]) - a).cross(camera.to_camera(mesh.vertices[f[2]]) - a);
        const double nn = n.norm();
        n = nn > 0 ? Vec3(n / nn) : Vec3::UnitZ();
        const Vec3 p = b[0] * a + b[1] * camera.to_camera(mesh.vertices[f[1]]) + b[2] * camera.to_camera(mesh.vertices[f[2]]);
        if (n.dot(-p) < 0) n = -n;
        const double lambert = std::max(0.0, n.dot(light));
        const float k = static_cast<float>(options.ambient + options.diffuse * lambert);
        out[i] = k * surface_albedo(mesh, t, b, options);
      }
  }, 8);
  return out;
}

Image encode_srgb_image(const std::vector<Vec3f>& linear, int width, int height, int s) {
  if (s < 1) throw InvalidInput("supersampling factor must be at least 1, got " + std::to_string(s));
  if (linear.size() != static_cast<std::size_t>(width) * s * height * s)
    throw InvalidInput("encode_srgb_image: buffer size does not match the image");
  Image img(width, height, 3);
  const int Ws = width * s;
  const float inv = 1.0f / static_cast<float>(s * s);
  parallel_for(static_cast<std::size_t>(height), [&](std::size_t yb, std::size_t ye) {
    for (std::size_t y = yb; y < ye; ++y)
      for (int x = 0; x < width; ++x) {
        Vec3f sum = Vec3f::Zero();
        for (int dy = 0; dy < s; ++dy)
          for (int dx = 0; dx < s; ++dx) sum += linear[(y * s + dy) * Ws + x * s + dx];
        sum *= inv;
        for (int c = 0; c < 3; ++c) img.at(x, static_cast<int>(y), c) = linear_to_srgb8(sum[c]);
      }
  }, 8);
  return img;
}

Image render_rgb(const std::vector<const TriangleMesh*>& meshes, const Camera& camera, const ShadeOptions& options,
                 int supersample) {
  if (supersample < 1 || supersample > 8)
    throw InvalidInput("supersampling factor must be 1 to 8, got " + std::to_string(supersample));
  const Camera big = scaled_camera(camera, supersample);
  const RasterBuffers buffers = rasterize(meshes, big, {});
  return encode_srgb_image(shade_linear(buffers, meshes, big, options), camera.width, camera.height, supersample);
}

}  // namespace a3syn
