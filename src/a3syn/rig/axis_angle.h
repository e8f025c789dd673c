#pragma once
// Axis-angle vectors as written out (issue 11 item 4): a fit may wander to angles beyond pi
// (or a full turn), which describe the same rotation as a shorter one; every writer of a
// rotation (result files, reports) passes it through here so readers always see an angle in
// [0, pi]. The optimiser's own state is left alone (the rotation penalty is not periodic).
#include "a3syn/core/math.h"

namespace a3syn {

//! The axis-angle vector of the same rotation with its angle in [0, pi] (at exactly pi either
//! axis direction describes it; the given one is kept).
Vec3 normalized_axis_angle(const Vec3& axis_angle);

}  // namespace a3syn
