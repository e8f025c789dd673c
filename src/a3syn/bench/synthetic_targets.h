#pragma once
// Exact targets made from a known pose, for tests, benches and the recovery report: which
// vertices a camera sees and where they project. Visibility here is the simple test that a
// vertex's normal faces the camera and it projects inside the image (no occlusion between
// parts; the rasterizer of the render module gives exact visibility).
#include <vector>

#include "a3syn/corr/bone_correspondence.h"
#include "a3syn/core/camera.h"

namespace a3syn {

//! Area-weighted vertex normals (#V) of a triangle set.
std::vector<Vec3> vertex_normals(const std::vector<Vec3>& vertices,
                                 const std::vector<Vec3i>& triangles);

//! Vertices whose normal faces the camera and whose projection lies inside the image, in
//! front of the near plane. Vertices without triangles count as facing.
std::vector<int> facing_vertices(const Camera& camera, const std::vector<Vec3>& vertices,
                                 const std::vector<Vec3i>& triangles);

//! Matches (score 1) at the exact projections of the listed vertices.
std::vector<VertexMatch> exact_matches(const Camera& camera, const std::vector<Vec3>& vertices,
                                       const std::vector<int>& visible);

//! A camera at `distance` from `center` at the given azimuth (about +Y, degrees, 0 = +Z) and
//! elevation (degrees), looking at the centre.
Camera orbit_camera(const Vec3& center, double distance, double azimuth_deg, double elevation_deg,
                    int width = 512, int height = 512, double fov_y_deg = 40.0);

}  // namespace a3syn
