#include "a3syn/rig/forward_kinematics.h"

#include <string>

#include "a3syn/core/errors.h"

namespace a3syn {

std::vector<Mat4> forward_kinematics(const RiggedAsset& asset, const std::vector<int>& order,
                                     const RigState& state, const std::vector<Vec3>& rotations) {
  std::vector<Mat4> world(asset.nodes.size(), Mat4::Identity());
  if (!rotations.empty() && rotations.size() != asset.nodes.size())
    throw InvalidInput("pose has " + std::to_string(rotations.size()) + " rotations for " +
                       std::to_string(asset.nodes.size()) + " nodes");
  if (state.locals.size() != asset.nodes.size())
    throw InvalidInput("rig state has " + std::to_string(state.locals.size()) + " local transforms for " +
                       std::to_string(asset.nodes.size()) + " nodes");
  for (int i : order) {
    const Vec3 a = rotations.empty() ? Vec3::Zero() : rotations[i];
    const Mat4 L = local_matrix(state.locals[i], a);
    const int p = asset.nodes[i].parent;
    world[i] = p >= 0 ? Mat4(world[p] * L) : L;
  }
  return world;
}

}  // namespace a3syn
