#include "a3syn/core/median.h"

#include <algorithm>
#include <cstddef>

namespace a3syn {

double upper_median(std::vector<double> v) {
  if (v.empty()) return 0;
  const auto mid = v.begin() + static_cast<std::ptrdiff_t>(v.size() / 2);
  std::nth_element(v.begin(), mid, v.end());
  return *mid;
}

}  // namespace a3syn
