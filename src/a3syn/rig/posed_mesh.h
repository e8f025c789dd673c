#pragma once
// The one "skin, then build a TriangleMesh": an asset in a rig state plus a pose as the flat,
// world-space mesh with materials that rendering, metrics and scenes read.
#include <vector>

#include "a3syn/asset/triangle_mesh.h"
#include "a3syn/rig/lbs.h"

namespace a3syn {

//! \param order topological_order(asset); \param data prepare_skinning(asset)
TriangleMesh posed_mesh(const RiggedAsset& asset, const SkinningData& data,
                        const std::vector<int>& order, const RigState& state, const Pose& pose);

//! Same, preparing the skinning tables here (one-off use).
TriangleMesh posed_mesh(const RiggedAsset& asset, const RigState& state, const Pose& pose = {});

}  // namespace a3syn
