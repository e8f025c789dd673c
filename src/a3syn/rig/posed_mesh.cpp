#include "a3syn/rig/posed_mesh.h"

#include "a3syn/rig/forward_kinematics.h"
#include "a3syn/rig/posed_asset.h"

namespace a3syn {

TriangleMesh posed_mesh(const RiggedAsset& asset, const SkinningData& data,
                        const std::vector<int>& order, const RigState& state, const Pose& pose) {
  return posed_triangle_mesh(asset, data, skin_asset(asset, data, order, state, pose));
}

TriangleMesh posed_mesh(const RiggedAsset& asset, const RigState& state, const Pose& pose) {
  return posed_mesh(asset, prepare_skinning(asset), topological_order(asset), state, pose);
}

}  // namespace a3syn
