#include "a3syn/optim/fit_pose.h"

#include <string>

#include "a3syn/core/errors.h"
#include "a3syn/rig/posed_asset.h"
#include "a3syn/rig/posed_mesh.h"

namespace a3syn {

Pose to_pose(const RiggedAsset& asset, const FitParameters& p) {
  const std::vector<int> bones = skin_joint_nodes(asset);
  if (bones.size() != p.A.size())
    throw InvalidInput("fit parameters have " + std::to_string(p.A.size()) +
                       " bone rotations, the rig has " + std::to_string(bones.size()) + " bones");
  Pose pose;
  pose.rotations.assign(asset.nodes.size(), Vec3::Zero());
  for (std::size_t b = 0; b < bones.size(); ++b) pose.rotations[bones[b]] = p.A[b];
  pose.global = p.T;
  return pose;
}

TriangleMesh posed_mesh(const RiggedAsset& asset, const FitParameters& p) {
  return posed_mesh(asset, rest_state(asset), p);
}

TriangleMesh posed_mesh(const RiggedAsset& asset, const RigState& state, const FitParameters& p) {
  return posed_mesh(asset, state, to_pose(asset, p));
}

}  // namespace a3syn
