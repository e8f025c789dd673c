#include "a3syn/core/camera.h"

#include <cmath>
#include <numbers>

#include "a3syn/core/errors.h"

namespace a3syn {

Camera camera_from_fov(int width, int height, double fov_y_deg) {
  if (width <= 0 || height <= 0)
    throw InvalidInput("camera image size must be positive, got " + std::to_string(width) + "x" +
                       std::to_string(height));
  if (!(fov_y_deg > 0 && fov_y_deg < 180))
    throw InvalidInput("field of view must be in (0, 180) degrees");
  Camera c;
  c.width = width;
  c.height = height;
  c.fy = 0.5 * height / std::tan(0.5 * fov_y_deg * std::numbers::pi / 180.0);
  c.fx = c.fy;
  c.cx = 0.5 * width;
  c.cy = 0.5 * height;
  return c;
}

Camera camera_from_focal(int width, int height, double fx, double fy) {
  if (width <= 0 || height <= 0)
    throw InvalidInput("camera image size must be positive, got " + std::to_string(width) + "x" +
                       std::to_string(height));
  if (!(fx > 0 && fy > 0 && std::isfinite(fx) && std::isfinite(fy)))
    throw InvalidInput("focal lengths must be positive and finite");
  Camera c;
  c.width = width;
  c.height = height;
  c.fx = fx;
  c.fy = fy;
  c.cx = 0.5 * width;
  c.cy = 0.5 * height;
  return c;
}

Camera scaled_camera(const Camera& camera, int factor) {
  if (factor < 1)
    throw InvalidInput("camera scale factor must be at least 1, got " + std::to_string(factor));
  Camera c = camera;
  c.width *= factor;
  c.height *= factor;
  c.fx *= factor;
  c.fy *= factor;
  c.cx *= factor;
  c.cy *= factor;
  return c;
}

void look_at(Camera& camera, const Vec3& eye, const Vec3& target, const Vec3& up) {
  if (!((target - eye).norm() > 0) || !eye.allFinite() || !target.allFinite())
    throw InvalidInput("look_at needs distinct finite eye and target points");
  const Vec3 forward = (target - eye).normalized();  // camera -Z
  Vec3 right = forward.cross(up);
  if (right.norm() < 1e-9)
    right = forward.cross(std::abs(forward.x()) < 0.9 ? Vec3::UnitX() : Vec3::UnitZ());
  right.normalize();
  const Vec3 cam_up = right.cross(forward);
  // Rows are the camera axes in world coordinates: +X right, +Y up, +Z backwards.
  camera.R.row(0) = right.transpose();
  camera.R.row(1) = cam_up.transpose();
  camera.R.row(2) = -forward.transpose();
  camera.t = -camera.R * eye;
}

Vec2 project(const Camera& c, const Vec3& x, double* depth) {
  const Vec3 p = c.to_camera(x);
  const double z = -p.z();
  if (depth) *depth = z;
  return image_point(c, p.x() / z, p.y() / z);
}

Vec3 pixel_ray(const Camera& c, double u, double v) {
  return c.R.transpose() * camera_ray(c, u, v);
}

Eigen::Matrix<double, 2, 3> project_jacobian(const Camera& c, const Vec3& x) {
  Eigen::Matrix<double, 2, 3> J;
  project_point(c, x, &J);
  return J;
}

}  // namespace a3syn
