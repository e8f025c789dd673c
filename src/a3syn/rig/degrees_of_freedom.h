#pragma once
// Which bones a fit may move by translation, read from the rig itself. Every bone rotates;
// a bone also translates when its own clips animate its translation beyond a tolerance
// (IK controllers, root motion on the hips), or when it is a skeleton root other than the
// main one and its subtree carries skin weight (a detached controller that still deforms).
// The main skeleton root never gets one: the global similarity's translation already moves
// it (root motion), and a second copy of that freedom would only be a gauge to pin down.
#include <string>
#include <vector>

#include "a3syn/asset/asset.h"
#include "a3syn/rig/lbs.h"

namespace a3syn {

struct DegreesOfFreedomOptions {
  bool translate = true;  //!< false: rotations only, as in the paper
  //! Non-empty: exactly these bones (by node name) translate, detection is skipped.
  std::vector<std::string> translate_bones;
  //! A clip translation counts when it moves the bone farther than this from its rest
  //! offset, in rest-pose body lengths (world units).
  double clip_translation_tolerance = 1e-3;
};

enum class TranslationReason { Clips, DetachedRoot, Requested };

struct TranslatedBone {
  int node = -1;
  TranslationReason reason = TranslationReason::Clips;
  int clips = 0;          //!< clips that translate it beyond the tolerance
  bool root = false;      //!< a skeleton root other than the main one (no skin joint above)
  bool weighted = false;  //!< its subtree carries skin weight
};

struct DegreesOfFreedom {
  std::vector<TranslatedBone> translated;  //!< ascending node index
  int bones = 0;                           //!< skin joints (all rotate)
  int clips = 0;                           //!< clips of the asset
  //! Bones the clips translate whose subtree carries no skin weight (pole targets): moving
  //! them changes no vertex, so they only rotate.
  std::vector<int> unweighted_moved;
  int main_root = -1;       //!< the root whose subtree carries the most skin weight
  int main_root_clips = 0;  //!< clips that translate it (carried by the similarity)
  //! Node indices of `translated`.
  std::vector<int> translated_nodes() const;
};

//! InvalidInput when translate_bones names a node that is not a skin joint.
DegreesOfFreedom degrees_of_freedom(const RiggedAsset& asset,
                                    const DegreesOfFreedomOptions& options = {});

//! The length unit of bone translations and of the clip tolerance: the largest extent of the
//! asset skinned in `state` with no articulation (world units), 1 for one without extent.
double rest_body_length(const RiggedAsset& asset, const SkinningData& data, const RigState& state);

//! One line per kind for `a3syn check` ("4 deforming joints are separate skeleton roots
//! moved by translation in 12 clips (IK controllers): they get translation").
std::vector<std::string> describe(const RiggedAsset& asset, const DegreesOfFreedom& dof);

}  // namespace a3syn
