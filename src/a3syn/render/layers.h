#pragma once
// The layers both stages read from one view of an object in a scene: RGB, the object's mask
// alone, its visible mask with the scene, depth, and which object vertices the camera sees.
#include <cstdint>
#include <vector>

#include "a3syn/core/image.h"
#include "a3syn/render/rasterizer.h"
#include "a3syn/render/shading.h"

namespace a3syn {

struct VisibilityOptions {
  //! A vertex is visible when its depth is at most (1 + tolerance) times the depth buffer,
  //! taking the farthest buffer value in a (2 window + 1)^2 neighbourhood of its pixel so
  //! vertices on silhouettes and on surfaces seen at grazing angles count as visible.
  double relative_tolerance = 0.01;
  int window = 1;
};

//! Per vertex 1 when visible from the camera in buffers (rendered with every occluder,
//! the object itself included), 0 when behind something, behind the camera or outside the
//! image. \param vertices #V world positions \return #V
std::vector<std::uint8_t> vertex_visibility(const std::vector<Vec3>& vertices,
                                            const RasterBuffers& buffers, const Camera& camera,
                                            const VisibilityOptions& options = {});

//! One-channel mask, 255 where the pixel shows mesh `mesh`.
Image mesh_mask(const RasterBuffers& buffers, int mesh);

//! Depth as an 8-bit picture for people: near white, far dark, background black.
Image depth_preview(const RasterBuffers& buffers);

//! Generalised winding number of a point with respect to a mesh (about 1 inside a closed
//! mesh, 0 outside; sign of the winding ignored).
double winding_number(const TriangleMesh& mesh, const Vec3& point);

struct LayerOptions {
  bool rgb = true;                //!< shade the object in the scene
  bool vertex_visibility = true;  //!< fill ObjectLayers::vertex_visible
  int supersample = 1;            //!< for the RGB layer only
  ShadeOptions shade;
  VisibilityOptions visibility;
};

struct ObjectLayers {
  Image rgb;              //!< object in the scene, 3 channels (empty unless asked)
  Image object_mask;      //!< object alone, 1 channel, 255 = object
  Image visible_mask;     //!< object pixels not hidden by the scene, 1 channel
  RasterBuffers buffers;  //!< object (mesh 0) and scene (mesh 1) together: depth and ids
  std::vector<std::uint8_t> vertex_visible;  //!< #V of the object
  int object_pixels = 0;                     //!< pixels of object_mask
  int visible_pixels = 0;                    //!< pixels of visible_mask
};

//! Renders the object (mesh 0) alone and with the scene (mesh 1; null for none).
//! InvalidInput for an empty object or scene and for a camera inside the object (winding number
//! above one half), besides rasterize's.
ObjectLayers render_layers(const TriangleMesh& object, const TriangleMesh* scene,
                           const Camera& camera, const LayerOptions& options = {});

}  // namespace a3syn
