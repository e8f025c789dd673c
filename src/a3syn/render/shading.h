#pragma once
// RGB images from the rasterizer's buffers: glTF base colour (texture x factor x vertex
// colour), Lambert shading from one directional light plus ambient, a background colour,
// optional supersampling. Shading is flat (face normals, turned towards the camera since
// back faces are drawn): the rigs are low-poly and the images only need to read clearly.
// Everything is opaque (base colour alpha is ignored) and textures are sampled bilinearly
// without mipmaps, wrapping (the asset model keeps no sampler settings).
#include <array>
#include <cstdint>
#include <vector>

#include "a3syn/core/image.h"
#include "a3syn/render/rasterizer.h"

namespace a3syn {

struct ShadeOptions {
  //! Direction towards the light in camera coordinates (+X right, +Y up, +Z towards the
  //! viewer): from above, a little right and in front of the object.
  Vec3 light_direction = Vec3(0.35, 0.6, 0.7);
  double ambient = 0.35;                                  //!< linear radiance added everywhere
  double diffuse = 0.7;                                   //!< strength of the Lambert term
  std::array<std::uint8_t, 3> background{255, 255, 255};  //!< sRGB background colour
  Vec3 default_color = Vec3::Constant(0.7);  //!< linear albedo of triangles without a material
  //! Per mesh (index into the meshes drawn), a linear factor on its albedo; meshes past the
  //! end are not tinted. The benchmark's relit oracle tints the object this way.
  std::vector<Vec3> mesh_tint;
};

//! Linear RGB radiance per pixel (#pixels), background included (decoded to linear).
std::vector<Vec3f> shade_linear(const RasterBuffers& buffers,
                                const std::vector<const TriangleMesh*>& meshes,
                                const Camera& camera, const ShadeOptions& options = {});

//! Linear albedo (base colour) of mesh triangle tri at barycentrics b (b0, b1, b2).
Vec3f surface_albedo(const TriangleMesh& mesh, int tri, const Vec3& b,
                     const ShadeOptions& options = {});

//! 3-channel sRGB image of the meshes. supersample s >= 1 renders at s times the size and
//! averages s x s blocks in linear space. InvalidInput as rasterize, or for s < 1.
Image render_rgb(const std::vector<const TriangleMesh*>& meshes, const Camera& camera,
                 const ShadeOptions& options = {}, int supersample = 1);

//! Linear radiance (#pixels of an image s times larger) averaged down by s and encoded to sRGB.
Image encode_srgb_image(const std::vector<Vec3f>& linear, int width, int height,
                        int supersample = 1);

}  // namespace a3syn
