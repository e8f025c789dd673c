#pragma once
#include <vector>

#include "a3syn/rig/pose.h"

namespace a3syn {

//! Node indices ordered parents before children (roots first). InvalidInput when the
//! hierarchy has a cycle or a parent index out of range.
std::vector<int> topological_order(const RiggedAsset& asset);

//! World matrices of every node (#nodes), before the pose's global similarity.
//! \param order from topological_order(asset)
//! \param rotations #nodes axis-angle articulations, or empty for none
std::vector<Mat4> forward_kinematics(const RiggedAsset& asset, const std::vector<int>& order,
                                     const RigState& state, const std::vector<Vec3>& rotations);

}  // namespace a3syn
