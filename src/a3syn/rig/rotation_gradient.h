#pragma once
// Derivatives of the axis-angle map R(a) = exp([a]) (Gallego and Yezzi 2015), the one
// nonlinear piece shared by the joint rotations and the global rotation.
#include <array>

#include "a3syn/core/math.h"

namespace a3syn {

//! dR/da_k for k = 0, 1, 2 at a. Near a = 0 a second-order expansion replaces the formula,
//! which divides by |a|^2.
std::array<Mat3, 3> rotation_derivatives(const Vec3& a);

//! Gradient of f(R(a)) given G = df/dR (3x3): g_k = <G, dR/da_k>.
Vec3 rotation_vjp(const Vec3& a, const Mat3& G);

}  // namespace a3syn
