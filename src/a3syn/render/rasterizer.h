#pragma once
// CPU z-buffer rasterizer over any set of triangle meshes (object + scene), multi-threaded
// over bands of rows. Per pixel it keeps the nearest surface: depth, mesh id, triangle id and,
// on request, barycentrics.
//
// Conventions:
// - Pixel (x, y) is sampled at its centre (x + 0.5, y + 0.5) (camera.h).
// - Depth is the distance along the camera's -Z axis (not along the ray), +inf where nothing.
// - Back faces are drawn: there is no culling, since scenes and rigs from the Internet are
//   often one-sided or inconsistently wound, and a mask must be the whole silhouette.
// - Triangles crossing the near plane (camera.near) are clipped against it, so geometry
//   behind the camera never shows; the kept part keeps the original triangle's id.
// - Coverage is watertight on shared edges (edge functions are evaluated in one canonical
//   direction per vertex pair, ties broken by a top-left style rule), so a pixel centre on
//   an edge shared by two triangles belongs to exactly one of them.
// - Interpolation is perspective-correct: 1/depth is interpolated linearly in the image, and
//   barycentrics are those of the camera ray's hit on the original 3D triangle.
#include <optional>
#include <vector>

#include "a3syn/asset/triangle_mesh.h"
#include "a3syn/core/camera.h"

namespace a3syn {

//! Inclusive pixel rectangle [x0, x1] x [y0, y1].
struct PixelWindow {
  int x0 = 0, y0 = 0, x1 = -1, y1 = -1;
  bool empty() const { return x0 > x1 || y0 > y1; }
};

struct RasterOptions {
  bool barycentrics =
      false;  //!< fill RasterBuffers::bary (costs one ray-triangle test per hit pixel)
  //! When set, only pixels inside it are drawn (the others stay background) and triangles
  //! missing it are dropped at setup. Inside the window every buffer is identical to the
  //! full render: a pixel's nearest surface never depends on triangles that do not cover it.
  //! The ring statistics use it to draw the scene only where the object is.
  std::optional<PixelWindow> window;
};

struct RasterBuffers {
  int width = 0;
  int height = 0;
  std::vector<float> depth;      //!< #pixels, row-major top row first; +inf where nothing
  std::vector<int> mesh_id;      //!< #pixels, index into the meshes given, -1 for background
  std::vector<int> triangle_id;  //!< #pixels, triangle index within that mesh, -1 for background
  //! #pixels when requested: (b1, b2) of the hit, point = (1-b1-b2) v0 + b1 v1 + b2 v2.
  std::vector<Vec2f> bary;

  std::size_t index(int x, int y) const { return static_cast<std::size_t>(y) * width + x; }
  std::size_t pixel_count() const { return static_cast<std::size_t>(width) * height; }
};

//! Renders the meshes (in world space) from the camera. InvalidInput for a camera without a
//! positive size or focal length, when the meshes hold no triangle at all, for vertex indices
//! out of range and for non-finite vertices.
RasterBuffers rasterize(const std::vector<const TriangleMesh*>& meshes, const Camera& camera,
                        const RasterOptions& options = {});

//! Barycentrics (b0, b1, b2) and depth of the camera ray through pixel point (u, v) hitting
//! the plane of triangle tri of mesh; false when the ray is parallel to it.
bool ray_barycentrics(const TriangleMesh& mesh, int tri, const Camera& camera, double u, double v,
                      Vec3& bary, double* depth = nullptr);

}  // namespace a3syn
