#pragma once
#include <vector>

#include "a3syn/asset/node_order.h"
#include "a3syn/rig/pose.h"

namespace a3syn {

//! World matrices of every node (#nodes), before the pose's global similarity.
//! \param order from topological_order(asset)
//! \param rotations #nodes axis-angle articulations, or empty for none
std::vector<Mat4> forward_kinematics(const RiggedAsset& asset, const std::vector<int>& order,
                                     const RigState& state, const std::vector<Vec3>& rotations);

}  // namespace a3syn
