#pragma once
// Pose error against a known target, shared by the recovery experiment and the cases bench:
// mean world-space joint position error over the bones that carry skin weight (a bone with
// none is invisible in every view, so no method can place it).
#include <vector>

#include "a3syn/optim/articulation.h"

namespace a3syn {

//! Bones whose own node carries skin weight (ascending).
std::vector<int> weighted_bones(const Articulation& model);

//! Mean |a_i - b_i| over the listed bones (0 for none).
double mean_joint_error(const std::vector<Vec3>& a, const std::vector<Vec3>& b,
                        const std::vector<int>& bones);

//! Mean |a_v - b_v| over all points (#V each; 0 for none).
double mean_point_error(const std::vector<Vec3>& a, const std::vector<Vec3>& b);

}  // namespace a3syn
