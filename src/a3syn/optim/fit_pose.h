#pragma once
// From fit parameters (bone order, Articulation::bone_node) to the rig's own terms: a Pose in
// node order and the posed mesh, so results can be rendered, measured and written. The one
// conversion of the fit's bone translations (D, body lengths) into the rig's local offsets;
// it always goes through the model, because only the model knows the bones' order and units.
#include "a3syn/asset/triangle_mesh.h"
#include "a3syn/optim/articulation.h"
#include "a3syn/optim/parameters.h"
#include "a3syn/rig/pose.h"

namespace a3syn {

//! Pose with rotations[bone_node[b]] = A[b], translations[bone_node[translated_bone[k]]] =
//! translation_unit[k] * D[k] (empty when the model has no translated bone; other nodes 0)
//! and the global similarity T, on the rig state the model was built on.
//! InvalidInput when p's counts differ from the model's.
Pose to_pose(const Articulation& model, const FitParameters& p);

//! The asset at the model's rig state posed by p, bone translations included.
//! \param state the state the model was built on
TriangleMesh posed_mesh(const RiggedAsset& asset, const RigState& state, const Articulation& model,
                        const FitParameters& p);

}  // namespace a3syn
