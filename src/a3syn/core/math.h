#pragma once
// Math aliases shared by every module. Double precision throughout the geometric core:
// the fitting gradients are checked against finite differences in double.
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

namespace a3syn {

using Vec2 = Eigen::Vector2d;
using Vec3 = Eigen::Vector3d;
using Vec4 = Eigen::Vector4d;
using Vec2f = Eigen::Vector2f;
using Vec3f = Eigen::Vector3f;
using Vec4f = Eigen::Vector4f;
using Vec3i = Eigen::Vector3i;
using Mat3 = Eigen::Matrix3d;
using Mat4 = Eigen::Matrix4d;
using Quat = Eigen::Quaterniond;
using Affine3 = Eigen::Affine3d;
using MatX = Eigen::MatrixXd;
using VecX = Eigen::VectorXd;

//! Rotation matrix of an axis-angle vector a (angle = |a|), exp of the skew matrix [a].
Mat3 rotation_from_axis_angle(const Vec3& a);

//! Axis-angle vector of a rotation matrix (angle in [0, pi]).
Vec3 axis_angle_from_rotation(const Mat3& R);

//! 4x4 matrix T * R * S from translation, unit quaternion and per-axis scale.
Mat4 compose_trs(const Vec3& t, const Quat& r, const Vec3& s);

}  // namespace a3syn
