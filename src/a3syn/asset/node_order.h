#pragma once
// The order of the node hierarchy, a property of the asset itself: readers validate it and
// forward kinematics walks it.
#include <vector>

#include "a3syn/asset/asset.h"

namespace a3syn {

//! Node indices ordered parents before children (roots first). InvalidInput when the
//! hierarchy has a cycle or a parent index out of range.
std::vector<int> topological_order(const RiggedAsset& asset);

}  // namespace a3syn
