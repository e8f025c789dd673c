#pragma once
// One robust centre for the modules that need it (the matcher's guided shift, the match audit,
// bone trimming, the bone filter's median scale).
#include <vector>

namespace a3syn {

//! The value at index size/2 of v sorted (the upper middle one of an even count); 0 for none.
double upper_median(std::vector<double> v);

}  // namespace a3syn
