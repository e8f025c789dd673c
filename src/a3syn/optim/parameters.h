#pragma once
// The unknowns of a fit (DESIGN.md 1 and 5): per-bone axis-angle rotations A, each in its
// joint's local frame (local = T * R * exp([a]) * S, rig/pose.h), and the global similarity
// T = (translation, rotation, log-scale), and for the bones that have the degree of freedom
// (rig/degrees_of_freedom.h) a translation in the parent's frame, in rest body lengths.
// Packed flat as
//   x = [a_0 (3), ..., a_{B-1} (3), translation (3), rotation (3), log_scale (1),
//        d_0 (3), ..., d_{M-1} (3)],
// with one parameter group per kind so each has its own learning rate; with M = 0 the
// layout is the paper's.
#include <string>
#include <vector>

#include "a3syn/core/math.h"
#include "a3syn/rig/pose.h"

namespace a3syn {

struct FitParameters {
  std::vector<Vec3> A;  //!< #B axis-angle, bone order of Articulation::bone_node
  Similarity T;
  //! #M bone translations, Articulation::translated_bone order, in rest body lengths along
  //! the parent's axes (empty when the rig has none)
  std::vector<Vec3> D;
};

//! A contiguous slice of the flat vector with its own learning rate.
struct ParameterGroup {
  std::string name;
  int begin = 0;
  int size = 0;
  double learning_rate = 0.0;
};

//! Length of the flat vector for B bones and M translated ones: 3B + 7 + 3M.
inline int packed_size(int bones, int translated = 0) { return 3 * bones + 7 + 3 * translated; }

//! Flat vector of p (length packed_size(p.A.size(), p.D.size())).
VecX pack(const FitParameters& p);

//! Inverse of pack; InvalidInput when x has the wrong length.
FitParameters unpack(const VecX& x, int bones, int translated = 0);

//! Learning rates of the paper (DESIGN.md 5): 1e-2 for A, translation and rotation, 1e-5 for
//! the log-scale.
struct LearningRates {
  double articulation = 1e-2;
  double translation = 1e-2;
  double rotation = 1e-2;
  double log_scale = 1e-5;
  //! Bone translations (ours; body lengths per step at most, like the radians of A).
  double bone_translation = 1e-2;
};

//! The groups "articulation", "translation", "rotation", "log_scale" for B bones, and
//! "bone_translation" when M > 0.
std::vector<ParameterGroup> parameter_groups(int bones, const LearningRates& rates = {},
                                             int translated = 0);

//! Rest articulation (all a = 0, d = 0) under a given similarity.
FitParameters rest_parameters(int bones, const Similarity& T, int translated = 0);

}  // namespace a3syn
