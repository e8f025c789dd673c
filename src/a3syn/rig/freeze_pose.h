#pragma once
// A rig state (clip or rest) plus an articulation written into the nodes' rest TRS, so a
// file opens in that pose and stays editable (every joint is still a node an artist rotates).
#include <vector>

#include "a3syn/rig/pose.h"

namespace a3syn {

//! The asset with node i's rest transform = local_matrix(state.locals[i], rotations[i],
//! translations[i]) (rig/pose.h) and its morph weights = state.morph_weights[i] (where given).
//! Nodes kept as a raw matrix stay matrices.
//! \param rotations #nodes axis-angle vectors or empty (no articulation)
//! \param translations #nodes offsets in the parent's frame or empty (none)
//! InvalidInput when state, rotations or translations do not have one entry per node.
RiggedAsset freeze_pose(const RiggedAsset& asset, const RigState& state,
                        const std::vector<Vec3>& rotations = {},
                        const std::vector<Vec3>& translations = {});

//! freeze_pose with the pose's rotations and translations (its global similarity is not
//! applied: writers put it on a root of their own).
RiggedAsset freeze_pose(const RiggedAsset& asset, const RigState& state, const Pose& pose);

}  // namespace a3syn
