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

//! How the segment from s to q meets triangle (a, b, c) as the winding number sees it:
//! kFrontToBack (+1) or kBackToFront (-1) when it passes through the interior from the side
//! (b - a) x (c - a) points to (the front) or from the back; 0 when it clearly misses;
//! kAmbiguous when rounding cannot tell (an end on or near the triangle, the segment through
//! or near an edge or a vertex, in or near its plane, or a degenerate triangle it is near).
//! Crossing from front to back raises the winding number by exactly 1.
enum SegmentCrossing : int { kBackToFront = -1, kNoCrossing = 0, kFrontToBack = 1, kAmbiguous = 2 };
SegmentCrossing segment_crossing(const Vec3& s, const Vec3& q, const Vec3& a, const Vec3& b,
                                 const Vec3& c);

}  // namespace a3syn
