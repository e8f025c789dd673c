#pragma once
// The signed solid angle of a triangle, the term of every winding number (the scene SDF's
// sign, the renderer's inside test).
#include "a3syn/core/math.h"

namespace a3syn {

//! Signed solid angle of triangle (a, b, c) seen from p (Van Oosterom and Strackee), in
//! [-2pi, 2pi]: negative when p is on the side its normal (b - a) x (c - a) points to, so
//! the sum over a closed outward mesh is 4pi inside and 0 outside. A point in the
//! triangle's own plane gets 0 (the principal value: it sees the triangle edge-on).
double triangle_solid_angle(const Vec3& p, const Vec3& a, const Vec3& b, const Vec3& c);

//! triangle_solid_angle with a polynomial atan2 (absolute error below 2e-5 sr): the fast
//! winding number's near field, whose tolerance is far coarser.
double triangle_solid_angle_fast(const Vec3& p, const Vec3& a, const Vec3& b, const Vec3& c);

}  // namespace a3syn
