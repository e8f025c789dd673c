#include "a3syn/rig/freeze_pose.h"

#include <string>

#include "a3syn/core/errors.h"

namespace a3syn {

RiggedAsset freeze_pose(const RiggedAsset& a, const RigState& state,
                        const std::vector<Vec3>& rotations, const std::vector<Vec3>& translations) {
  const std::size_t n = a.nodes.size();
  if (state.locals.size() != n || state.morph_weights.size() != n)
    throw InvalidInput("freeze_pose: the rig state has " + std::to_string(state.locals.size()) +
                       " nodes, the asset " + std::to_string(n));
  if (!rotations.empty() && rotations.size() != n)
    throw InvalidInput("freeze_pose: " + std::to_string(rotations.size()) +
                       " rotations for an asset with " + std::to_string(n) + " nodes");
  if (!translations.empty() && translations.size() != n)
    throw InvalidInput("freeze_pose: " + std::to_string(translations.size()) +
                       " translations for an asset with " + std::to_string(n) + " nodes");
  RiggedAsset posed = a;
  for (std::size_t i = 0; i < n; ++i) {
    Node& node = posed.nodes[i];
    const LocalTransform& l = state.locals[i];
    const Vec3 r = rotations.empty() ? Vec3::Zero() : rotations[i];
    const Vec3 d = translations.empty() ? Vec3::Zero() : translations[i];
    if (l.use_matrix) {
      node.has_matrix = true;
      node.matrix = local_matrix(l, r, d);
    } else {
      node.has_matrix = false;
      node.translation = l.translation + d;
      node.rotation = l.rotation.normalized();
      if (r.squaredNorm() > 0)
        node.rotation = node.rotation * Quat(Eigen::AngleAxisd(r.norm(), r.normalized()));
      node.scale = l.scale;
    }
    if (!state.morph_weights[i].empty()) node.weights = state.morph_weights[i];
  }
  return posed;
}

RiggedAsset freeze_pose(const RiggedAsset& asset, const RigState& state, const Pose& pose) {
  return freeze_pose(asset, state, pose.rotations, pose.translations);
}

}  // namespace a3syn
