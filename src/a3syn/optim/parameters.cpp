#include "a3syn/optim/parameters.h"

#include <string>

#include "a3syn/core/errors.h"

namespace a3syn {

VecX pack(const FitParameters& p) {
  const int B = static_cast<int>(p.A.size());
  const int M = static_cast<int>(p.D.size());
  VecX x(packed_size(B, M));
  for (int b = 0; b < B; ++b) x.segment<3>(3 * b) = p.A[b];
  x.segment<3>(3 * B) = p.T.translation;
  x.segment<3>(3 * B + 3) = p.T.rotation;
  x[3 * B + 6] = p.T.log_scale;
  for (int m = 0; m < M; ++m) x.segment<3>(3 * B + 7 + 3 * m) = p.D[m];
  return x;
}

FitParameters unpack(const VecX& x, int bones, int translated) {
  if (x.size() != packed_size(bones, translated))
    throw InvalidInput("parameter vector has " + std::to_string(x.size()) + " entries, expected " +
                       std::to_string(packed_size(bones, translated)) + " for " +
                       std::to_string(bones) + " bones and " + std::to_string(translated) +
                       " bone translations");
  FitParameters p;
  p.A.resize(bones);
  for (int b = 0; b < bones; ++b) p.A[b] = x.segment<3>(3 * b);
  p.T.translation = x.segment<3>(3 * bones);
  p.T.rotation = x.segment<3>(3 * bones + 3);
  p.T.log_scale = x[3 * bones + 6];
  p.D.resize(translated);
  for (int m = 0; m < translated; ++m) p.D[m] = x.segment<3>(3 * bones + 7 + 3 * m);
  return p;
}

std::vector<ParameterGroup> parameter_groups(int bones, const LearningRates& r, int translated) {
  std::vector<ParameterGroup> g = {{"articulation", 0, 3 * bones, r.articulation},
                                   {"translation", 3 * bones, 3, r.translation},
                                   {"rotation", 3 * bones + 3, 3, r.rotation},
                                   {"log_scale", 3 * bones + 6, 1, r.log_scale}};
  if (translated > 0)
    g.push_back({"bone_translation", 3 * bones + 7, 3 * translated, r.bone_translation});
  return g;
}

FitParameters rest_parameters(int bones, const Similarity& T, int translated) {
  FitParameters p;
  p.A.assign(bones, Vec3::Zero());
  p.T = T;
  p.D.assign(translated, Vec3::Zero());
  return p;
}

}  // namespace a3syn
