#pragma once
// From fit parameters (bone order, Articulation::bone_node) to the rig's own terms: a Pose in
// node order and the posed mesh, so results can be rendered, measured and written.
#include "a3syn/asset/triangle_mesh.h"
#include "a3syn/optim/parameters.h"
#include "a3syn/rig/pose.h"

namespace a3syn {

//! Pose with rotations[bone_node[b]] = A[b] (other nodes 0) and the global similarity T.
//! Bones are skin_joint_nodes(asset); InvalidInput when p has a different bone count.
Pose to_pose(const RiggedAsset& asset, const FitParameters& p);

//! The asset at state (rest by default) posed by p.
TriangleMesh posed_mesh(const RiggedAsset& asset, const FitParameters& p);
TriangleMesh posed_mesh(const RiggedAsset& asset, const RigState& state, const FitParameters& p);

}  // namespace a3syn
