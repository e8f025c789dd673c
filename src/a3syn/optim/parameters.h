#pragma once
// The unknowns of a fit (DESIGN.md 1 and 5): per-bone axis-angle rotations A, each in its
// joint's local frame (local = T * R * exp([a]) * S, rig/pose.h), and the global similarity
// T = (translation, rotation, log-scale). Packed flat as
//   x = [a_0 (3), ..., a_{B-1} (3), translation (3), rotation (3), log_scale (1)],
// with one parameter group per kind so each has its own learning rate.
#include <string>
#include <vector>

#include "a3syn/core/math.h"
#include "a3syn/rig/pose.h"

namespace a3syn {

struct FitParameters {
  std::vector<Vec3> A;  //!< #B axis-angle, bone order of Articulation::bone_node
  Similarity T;
};

//! A contiguous slice of the flat vector with its own learning rate.
struct ParameterGroup {
  std::string name;
  int begin = 0;
  int size = 0;
  double learning_rate = 0.0;
};

//! Length of the flat vector for B bones: 3B + 7.
inline int packed_size(int bones) { return 3 * bones + 7; }

//! Flat vector of p (length packed_size(p.A.size())).
VecX pack(const FitParameters& p);

//! Inverse of pack; InvalidInput when x has the wrong length for `bones`.
FitParameters unpack(const VecX& x, int bones);

//! Learning rates of the paper (DESIGN.md 5): 1e-2 for A, translation and rotation, 1e-5 for
//! the log-scale.
struct LearningRates {
  double articulation = 1e-2;
  double translation = 1e-2;
  double rotation = 1e-2;
  double log_scale = 1e-5;
};

//! The four groups "articulation", "translation", "rotation", "log_scale" for B bones.
std::vector<ParameterGroup> parameter_groups(int bones, const LearningRates& rates = {});

//! Rest articulation (all a = 0) under a given similarity.
FitParameters rest_parameters(int bones, const Similarity& T);

}  // namespace a3syn
