#pragma once
// Exact targets made from a known pose, for tests, benches and the recovery report: which
// vertices a camera sees and where they project.
#include <vector>

#include "a3syn/core/camera.h"
#include "a3syn/corr/bone_correspondence.h"
#include "a3syn/render/layers.h"

namespace a3syn {

//! Vertices of a mesh (vertices, triangles) that the camera sees, by render's one visibility
//! definition (render/layers.h vertex_visibility over a z-buffer of the mesh itself).
std::vector<int> visible_vertices(const Camera& camera, const std::vector<Vec3>& vertices,
                                  const std::vector<Vec3i>& triangles,
                                  const VisibilityOptions& options = {});

//! Matches (score 1) at the exact projections of the listed vertices.
std::vector<VertexMatch> exact_matches(const Camera& camera, const std::vector<Vec3>& vertices,
                                       const std::vector<int>& visible);

//! A camera at `distance` from `center` at the given azimuth (about +Y, degrees, 0 = +Z) and
//! elevation (degrees), looking at the centre.
Camera orbit_camera(const Vec3& center, double distance, double azimuth_deg, double elevation_deg,
                    int width = 512, int height = 512, double fov_y_deg = 40.0);

}  // namespace a3syn
