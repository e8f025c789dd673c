#pragma once
// Pinhole camera, glTF/OpenGL convention: camera looks down its -Z axis, +Y up, +X right.
// Pixel coordinates: u to the right, v down, origin at the top-left corner of the image,
// pixel centres at half-integers (pixel (0,0) covers [0,1)x[0,1)).
#include "a3syn/core/math.h"

namespace a3syn {

struct Camera {
  int width = 512;
  int height = 512;
  double fx = 0, fy = 0;      //!< focal lengths in pixels
  double cx = 0, cy = 0;      //!< principal point in pixels
  Mat3 R = Mat3::Identity();  //!< world -> camera rotation
  Vec3 t = Vec3::Zero();      //!< world -> camera translation: x_cam = R x + t
  double near = 0.01;

  Vec3 to_camera(const Vec3& x) const { return R * x + t; }
  Vec3 position() const { return -R.transpose() * t; }
  //! World direction of the optical axis (the camera looks along -z of its frame).
  Vec3 viewing_direction() const { return -R.row(2).transpose(); }
};

//! Intrinsics from a vertical field of view in degrees (square pixels, centred principal point).
Camera camera_from_fov(int width, int height, double fov_y_deg);

//! Intrinsics from focal lengths in pixels (principal point at the image centre).
Camera camera_from_focal(int width, int height, double fx, double fy);

//! The same view at factor times the resolution (supersampling): sizes, focal lengths and
//! principal point scaled, extrinsics kept.
Camera scaled_camera(const Camera& camera, int factor);

//! Sets the extrinsics so the camera at eye looks at target with the given up direction.
void look_at(Camera& camera, const Vec3& eye, const Vec3& target, const Vec3& up = Vec3::UnitY());

// The pinhole model lives in the two inline maps below; everything that projects or casts
// rays (the fit's hot loop and the rasterizer included) goes through them.

//! Pixel of a camera-space point given its normalised coordinates (x / depth, y / depth);
//! v grows downwards while camera +Y is up.
inline Vec2 image_point(const Camera& c, double x_over_depth, double y_over_depth) {
  return Vec2(c.cx + c.fx * x_over_depth, c.cy - c.fy * y_over_depth);
}

//! Camera-space direction of the ray through pixel point (u, v), scaled so that the ray
//! parameter equals depth (the inverse of image_point).
inline Vec3 camera_ray(const Camera& c, double u, double v) {
  return Vec3((u - c.cx) / c.fx, -(v - c.cy) / c.fy, -1.0);
}

//! Pixel (u, v) of world point x; also its depth (distance along -Z, positive in front).
Vec2 project(const Camera& camera, const Vec3& x, double* depth = nullptr);

//! project() and, when J is given, its 2x3 Jacobian d(u,v)/dx in one pass.
inline Vec2 project_point(const Camera& c, const Vec3& x,
                          Eigen::Matrix<double, 2, 3>* J = nullptr) {
  const Vec3 p = c.to_camera(x);
  const double iz = -1.0 / p.z();
  if (J) {
    Eigen::Matrix<double, 2, 3> dp;
    dp << c.fx * iz, 0, c.fx * p.x() * iz * iz, 0, -c.fy * iz, -c.fy * p.y() * iz * iz;
    *J = dp * c.R;
  }
  return image_point(c, p.x() * iz, p.y() * iz);
}

//! World-space direction of the ray through pixel point (u, v) (pixel centres at half
//! integers), scaled so that the ray parameter equals depth: eye + depth * d.
Vec3 pixel_ray(const Camera& camera, double u, double v);

//! 2x3 Jacobian d(u,v)/dx of project at world point x.
Eigen::Matrix<double, 2, 3> project_jacobian(const Camera& camera, const Vec3& x);

}  // namespace a3syn
