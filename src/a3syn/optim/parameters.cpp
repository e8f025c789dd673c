#include "a3syn/optim/parameters.h"

#include <string>

#include "a3syn/core/errors.h"

namespace a3syn {

VecX pack(const FitParameters& p) {
  const int B = static_cast<int>(p.A.size());
  VecX x(packed_size(B));
  for (int b = 0; b < B; ++b) x.segment<3>(3 * b) = p.A[b];
  x.segment<3>(3 * B) = p.T.translation;
  x.segment<3>(3 * B + 3) = p.T.rotation;
  x[3 * B + 6] = p.T.log_scale;
  return x;
}

FitParameters unpack(const VecX& x, int bones) {
  if (x.size() != packed_size(bones))
    throw InvalidInput("parameter vector has " + std::to_string(x.size()) + " entries, expected " +
                       std::to_string(packed_size(bones)) + " for " + std::to_string(bones) +
                       " bones");
  FitParameters p;
  p.A.resize(bones);
  for (int b = 0; b < bones; ++b) p.A[b] = x.segment<3>(3 * b);
  p.T.translation = x.segment<3>(3 * bones);
  p.T.rotation = x.segment<3>(3 * bones + 3);
  p.T.log_scale = x[3 * bones + 6];
  return p;
}

std::vector<ParameterGroup> parameter_groups(int bones, const LearningRates& r) {
  return {{"articulation", 0, 3 * bones, r.articulation},
          {"translation", 3 * bones, 3, r.translation},
          {"rotation", 3 * bones + 3, 3, r.rotation},
          {"log_scale", 3 * bones + 6, 1, r.log_scale}};
}

FitParameters rest_parameters(int bones, const Similarity& T) {
  FitParameters p;
  p.A.assign(bones, Vec3::Zero());
  p.T = T;
  return p;
}

}  // namespace a3syn
