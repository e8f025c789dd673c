#pragma once
// Adam (Kingma and Ba 2015) with parameter groups, each its own learning rate.
#include <vector>

#include "a3syn/optim/parameters.h"

namespace a3syn {

struct AdamOptions {
  double beta1 = 0.9;
  double beta2 = 0.999;
  double epsilon = 1e-8;
};

class Adam {
 public:
  //! InvalidInput when the groups overlap or leave entries of [0, size) uncovered.
  Adam(int size, const std::vector<ParameterGroup>& groups, const AdamOptions& options = {});
  //! x -= lr * m_hat / (sqrt(v_hat) + eps) with the moment estimates updated from g.
  void step(VecX& x, const VecX& g);
  void reset();
  int steps() const { return t_; }

 private:
  AdamOptions o_;
  VecX lr_, m_, v_;
  int t_ = 0;
};

}  // namespace a3syn
