#pragma once
// Exact per-triangle primitives the BVH, the SDF and the brute-force tests share.
#include "a3syn/core/math.h"

namespace a3syn {

//! Closest point of triangle (a, b, c) to p (Ericson, Real-Time Collision Detection 5.1.5);
//! exact for degenerate triangles too. Returns the squared distance.
double closest_point_on_triangle(const Vec3& p, const Vec3& a, const Vec3& b, const Vec3& c,
                                 Vec3* closest = nullptr);

//! Signed solid angle of triangle (a, b, c) seen from p (Van Oosterom and Strackee), in
//! [-2pi, 2pi]: negative when p is on the side its normal (b - a) x (c - a) points to, so
//! the sum over a closed outward mesh is 4pi inside and 0 outside. A point in the
//! triangle's own plane gets 0 (the principal value: it sees the triangle edge-on).
double triangle_solid_angle(const Vec3& p, const Vec3& a, const Vec3& b, const Vec3& c);

//! Ray-triangle intersection (Moeller-Trumbore); t along dir when it hits with t in
//! [t_min, t_max], else a negative value.
double ray_triangle(const Vec3& origin, const Vec3& dir, const Vec3& a, const Vec3& b,
                    const Vec3& c, double t_min, double t_max);

}  // namespace a3syn
