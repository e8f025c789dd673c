#pragma once
// Exact per-triangle primitives the BVH, the SDF and the brute-force tests share.
#include "a3syn/core/math.h"
#include "a3syn/core/solid_angle.h"

namespace a3syn {

//! Closest point of triangle (a, b, c) to p (Ericson, Real-Time Collision Detection 5.1.5);
//! exact for degenerate triangles too. Returns the squared distance.
double closest_point_on_triangle(const Vec3& p, const Vec3& a, const Vec3& b, const Vec3& c,
                                 Vec3* closest = nullptr);

//! Ray-triangle intersection (Moeller-Trumbore); t along dir when it hits with t in
//! [t_min, t_max], else a negative value.
double ray_triangle(const Vec3& origin, const Vec3& dir, const Vec3& a, const Vec3& b,
                    const Vec3& c, double t_min, double t_max);

}  // namespace a3syn
