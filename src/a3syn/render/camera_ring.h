#pragma once
// Camera rings around an object (DESIGN.md 5): elevations 10, 25, 40, 55, 70 degrees, 20
// azimuths each, all at one distance that fits the object's bounding sphere in the view
// with a margin, all looking at the sphere's centre, +Y up.
//
// Azimuth 0 puts the camera on the object's +Z side (glTF models face +Z, so that is the
// front view); azimuth grows towards +X: position = c + d (cos el sin az, sin el, cos el cos az).
// Views are ordered elevation-major: view = elevation_index * azimuths + azimuth_index.
#include <vector>

#include "a3syn/core/camera.h"

namespace a3syn {

struct BoundingSphere {
  Vec3 center = Vec3::Zero();
  double radius = 0;
};

//! Centre of the axis-aligned box and the largest distance from it. InvalidInput for no
//! points or non-finite ones.
BoundingSphere bounding_sphere(const std::vector<Vec3>& points);

struct RingOptions {
  std::vector<double> elevations_deg{10, 25, 40, 55, 70};
  int azimuths = 20;
  double azimuth_start_deg = 0;
  double fov_y_deg = 40;  //!< vertical field of view
  double margin = 1.15;   //!< the sphere's radius times this fills half the narrower field of view
  int width = 512;
  int height = 512;
};

struct RingView {
  Camera camera;
  double azimuth_deg = 0;
  double elevation_deg = 0;
};

//! Distance at which the sphere (radius x margin) just fits the narrower field of view.
double fitting_distance(const BoundingSphere& sphere, const RingOptions& options);

//! One camera at (azimuth, elevation) and distance from the sphere's centre, looking at it.
//! InvalidInput when distance <= radius (the camera would be inside the object's bounding
//! sphere) or the image size is not positive.
Camera orbit_camera(const BoundingSphere& sphere, double azimuth_deg, double elevation_deg,
                    double distance, const RingOptions& options = {});

//! The whole ring (#elevations x azimuths views) at fitting_distance.
std::vector<RingView> camera_ring(const BoundingSphere& sphere, const RingOptions& options = {});

}  // namespace a3syn
