#include "a3syn/optim/adam.h"

#include <cmath>
#include <string>

#include "a3syn/core/errors.h"

namespace a3syn {

Adam::Adam(int size, const std::vector<ParameterGroup>& groups, const AdamOptions& options)
    : o_(options), lr_(VecX::Constant(size, -1.0)), m_(VecX::Zero(size)), v_(VecX::Zero(size)) {
  for (const ParameterGroup& g : groups) {
    if (g.begin < 0 || g.size < 0 || g.begin + g.size > size)
      throw InvalidInput("parameter group " + g.name + " lies outside the " + std::to_string(size) +
                         " parameters");
    for (int i = g.begin; i < g.begin + g.size; ++i) {
      if (lr_[i] >= 0.0)
        throw InvalidInput("parameter groups overlap at entry " + std::to_string(i));
      lr_[i] = g.learning_rate;
    }
  }
  for (int i = 0; i < size; ++i)
    if (lr_[i] < 0.0) throw InvalidInput("parameter " + std::to_string(i) + " is in no group");
}

void Adam::step(VecX& x, const VecX& g) {
  ++t_;
  const double c1 = 1.0 / (1.0 - std::pow(o_.beta1, t_));
  const double c2 = 1.0 / (1.0 - std::pow(o_.beta2, t_));
  m_ = o_.beta1 * m_ + (1.0 - o_.beta1) * g;
  v_ = o_.beta2 * v_ + (1.0 - o_.beta2) * g.cwiseAbs2();
  x.array() -= lr_.array() * (m_.array() * c1) / ((v_.array() * c2).sqrt() + o_.epsilon);
}

void Adam::reset() {
  m_.setZero();
  v_.setZero();
  t_ = 0;
}

}  // namespace a3syn
