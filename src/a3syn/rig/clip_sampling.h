#pragma once
// Sampling animation clips (glTF semantics, DESIGN.md 8): LINEAR (slerp on the shorter arc
// for rotations), STEP (hold the earlier key), CUBICSPLINE (Hermite, tangents scaled by the
// key interval); hold the end values outside the key range; normalise quaternions.
#include <string>

#include "a3syn/rig/pose.h"

namespace a3syn {

//! Values (sampler.components wide) of one sampler at time t.
std::vector<double> sample_sampler(const AnimationSampler& sampler, double t, bool is_rotation);

//! Rest state with every channel of the clip applied at time t.
RigState sample_clip(const RiggedAsset& asset, const Clip& clip, double t);

//! Same, clip by name; InvalidInput naming the clip and listing those the asset has.
RigState sample_clip(const RiggedAsset& asset, const std::string& clip_name, double t);

}  // namespace a3syn
