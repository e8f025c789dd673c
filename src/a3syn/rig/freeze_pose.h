#pragma once
// A rig state (clip or rest) plus an articulation written into the nodes' rest TRS, so a
// file opens in that pose and stays editable (every joint is still a node an artist rotates).
#include <vector>

#include "a3syn/rig/pose.h"

namespace a3syn {

//! The asset with node i's rest transform = state.locals[i] * exp([rotations[i]]) and its morph
//! weights = state.morph_weights[i] (where given). Nodes kept as a raw matrix stay matrices.
//! \param rotations #nodes axis-angle vectors or empty (no articulation)
//! InvalidInput when state or rotations do not have one entry per node.
RiggedAsset freeze_pose(const RiggedAsset& asset, const RigState& state,
                        const std::vector<Vec3>& rotations = {});

}  // namespace a3syn
