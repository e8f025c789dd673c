#include "a3syn/render/shading.h"

#include <algorithm>
#include <string>

#include "a3syn/core/errors.h"
#include "a3syn/core/parallel.h"
#include "a3syn/render/color.h"

namespace a3syn {

Vec3f surface_albedo(const TriangleMesh& mesh, int tri, const Vec3& b,
                     const ShadeOptions& options) {
  const int mat =
      tri < static_cast<int>(mesh.triangle_material.size()) ? mesh.triangle_material[tri] : -1;
  const Vec3i& f = mesh.triangles[tri];
  Vec4f color = Vec4f(static_cast<float>(options.default_color.x()),
                      static_cast<float>(options.default_color.y()),
                      static_cast<float>(options.default_color.z()), 1.0f);
  if (mat >= 0 && mat < static_cast<int>(mesh.materials.size())) {
    const Material& m = mesh.materials[mat];
    color = m.base_color_factor.cast<float>();
    const int tex = m.base_color_texture;
    if (tex >= 0 && tex < static_cast<int>(mesh.textures.size()) &&
        mesh.uvs.size() == mesh.vertices.size()) {
      const Vec2 uv = b[0] * mesh.uvs[f[0]] + b[1] * mesh.uvs[f[1]] + b[2] * mesh.uvs[f[2]];
      color = color.cwiseProduct(sample_texture_linear(mesh.textures[tex], uv.x(), uv.y()));
    }
  }
  if (mesh.colors.size() == mesh.vertices.size())
    color = color.cwiseProduct(
        (b[0] * mesh.colors[f[0]] + b[1] * mesh.colors[f[1]] + b[2] * mesh.colors[f[2]])
            .cast<float>());
  return color.head<3>();
}

std::vector<Vec3f> shade_linear(const RasterBuffers& buffers,
                                const std::vector<const TriangleMesh*>& meshes,
                                const Camera& camera, const ShadeOptions& options) {
  if (buffers.width != camera.width || buffers.height != camera.height)
    throw InvalidInput("shading: buffers are " + std::to_string(buffers.width) + "x" +
                       std::to_string(buffers.height) + " but the camera is " +
                       std::to_string(camera.width) + "x" + std::to_string(camera.height));
  const Vec3f background(srgb8_to_linear(options.background[0]),
                         srgb8_to_linear(options.background[1]),
                         srgb8_to_linear(options.background[2]));
  Vec3 light = options.light_direction;
  if (!(light.norm() > 0)) throw InvalidInput("shading: light direction must not be zero");
  light.normalize();
  std::vector<Vec3f> out(buffers.pixel_count(), background);
  // Camera-space vertices, and the light factor of each triangle (flat shading makes it
  // one number per triangle), once per view.
  std::vector<std::vector<Vec3>> cam_vertices(meshes.size());
  std::vector<std::vector<float>> light_factor(meshes.size());
  for (std::size_t m = 0; m < meshes.size(); ++m) {
    const TriangleMesh& mesh = *meshes[m];
    cam_vertices[m].resize(mesh.vertices.size());
    parallel_for(
        mesh.vertices.size(),
        [&](std::size_t b, std::size_t e) {
          for (std::size_t i = b; i < e; ++i)
            cam_vertices[m][i] = camera.to_camera(mesh.vertices[i]);
        },
        4096);
    light_factor[m].resize(mesh.triangles.size());
    parallel_for(
        mesh.triangles.size(),
        [&](std::size_t b, std::size_t e) {
          for (std::size_t t = b; t < e; ++t) {
            const Vec3i& f = mesh.triangles[t];
            const Vec3& a = cam_vertices[m][f[0]];
            Vec3 n = (cam_vertices[m][f[1]] - a).cross(cam_vertices[m][f[2]] - a);
            const double nn = n.norm();
            n = nn > 0 ? Vec3(n / nn) : Vec3::UnitZ();
            // Turned towards the camera (at the origin): every point of the plane is on the same
            // side, so the corner a decides.
            if (n.dot(a) > 0) n = -n;
            light_factor[m][t] =
                static_cast<float>(options.ambient + options.diffuse * std::max(0.0, n.dot(light)));
          }
        },
        1024);
  }
  const int W = buffers.width;
  parallel_for(
      static_cast<std::size_t>(buffers.height),
      [&](std::size_t yb, std::size_t ye) {
        for (std::size_t y = yb; y < ye; ++y)
          for (int x = 0; x < W; ++x) {
            const std::size_t i = buffers.index(x, static_cast<int>(y));
            const int m = buffers.mesh_id[i];
            if (m < 0) continue;
            const int t = buffers.triangle_id[i];
            const Vec3i& f = meshes[m]->triangles[t];
            const Vec3& a = cam_vertices[m][f[0]];
            const Vec3 e1 = cam_vertices[m][f[1]] - a, e2 = cam_vertices[m][f[2]] - a;
            // Camera ray through the pixel centre (depth = ray parameter) against the triangle.
            const Vec3 d = camera_ray(camera, x + 0.5, y + 0.5);
            Vec3 b = Vec3::Constant(1.0 / 3);
            const Vec3 pv = d.cross(e2);
            const double det = e1.dot(pv);
            if (det != 0 && std::isfinite(det)) {
              const double inv = 1.0 / det;
              const double b1 = -a.dot(pv) * inv, b2 = d.dot((-a).cross(e1)) * inv;
              b = Vec3(1 - b1 - b2, b1, b2);
            }
            Vec3f albedo = surface_albedo(*meshes[m], t, b, options);
            if (m < static_cast<int>(options.mesh_tint.size()))
              albedo = albedo.cwiseProduct(options.mesh_tint[m].cast<float>());
            out[i] = light_factor[m][t] * albedo;
          }
      },
      8);
  return out;
}

Image encode_srgb_image(const std::vector<Vec3f>& linear, int width, int height, int s) {
  if (s < 1)
    throw InvalidInput("supersampling factor must be at least 1, got " + std::to_string(s));
  if (linear.size() != static_cast<std::size_t>(width) * s * height * s)
    throw InvalidInput("encode_srgb_image: buffer size does not match the image");
  Image img(width, height, 3);
  const int Ws = width * s;
  const float inv = 1.0f / static_cast<float>(s * s);
  parallel_for(
      static_cast<std::size_t>(height),
      [&](std::size_t yb, std::size_t ye) {
        for (std::size_t y = yb; y < ye; ++y)
          for (int x = 0; x < width; ++x) {
            Vec3f sum = Vec3f::Zero();
            for (int dy = 0; dy < s; ++dy)
              for (int dx = 0; dx < s; ++dx) sum += linear[(y * s + dy) * Ws + x * s + dx];
            sum *= inv;
            for (int c = 0; c < 3; ++c) img.at(x, static_cast<int>(y), c) = linear_to_srgb8(sum[c]);
          }
      },
      8);
  return img;
}

Image render_rgb(const std::vector<const TriangleMesh*>& meshes, const Camera& camera,
                 const ShadeOptions& options, int supersample) {
  if (supersample < 1 || supersample > 8)
    throw InvalidInput("supersampling factor must be 1 to 8, got " + std::to_string(supersample));
  const Camera big = scaled_camera(camera, supersample);
  const RasterBuffers buffers = rasterize(meshes, big, {});
  return encode_srgb_image(shade_linear(buffers, meshes, big, options), camera.width, camera.height,
                           supersample);
}

}  // namespace a3syn
