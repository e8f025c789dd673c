#include "a3syn/optim/fit_pose.h"

#include <string>

#include "a3syn/core/errors.h"
#include "a3syn/rig/posed_mesh.h"

namespace a3syn {

Pose to_pose(const Articulation& m, const FitParameters& p) {
  if (static_cast<int>(p.A.size()) != m.bone_count() ||
      static_cast<int>(p.D.size()) != m.translated_count())
    throw InvalidInput("fit parameters have " + std::to_string(p.A.size()) + " rotations and " +
                       std::to_string(p.D.size()) + " translations, the model " +
                       std::to_string(m.bone_count()) + " and " +
                       std::to_string(m.translated_count()));
  Pose pose;
  pose.rotations.assign(m.node_count(), Vec3::Zero());
  for (int b = 0; b < m.bone_count(); ++b) pose.rotations[m.bone_node()[b]] = p.A[b];
  if (m.translated_count() > 0) {
    pose.translations.assign(m.node_count(), Vec3::Zero());
    for (int k = 0; k < m.translated_count(); ++k)
      pose.translations[m.bone_node()[m.translated_bone()[k]]] = m.translation_unit()[k] * p.D[k];
  }
  pose.global = p.T;
  return pose;
}

TriangleMesh posed_mesh(const RiggedAsset& asset, const RigState& state, const Articulation& m,
                        const FitParameters& p) {
  return posed_mesh(asset, state, to_pose(m, p));
}

}  // namespace a3syn
