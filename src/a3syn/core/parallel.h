#pragma once
// One place that decides how loops run in parallel, so modules never pick a thread library.
#include <cstddef>
#include <functional>

namespace a3syn {

//! Calls body(begin, end) on disjoint chunks covering [0, n), in parallel on all cores.
//! grain = smallest chunk worth a task.
void parallel_for(std::size_t n, const std::function<void(std::size_t, std::size_t)>& body,
                  std::size_t grain = 1);

//! Number of worker threads parallel_for uses.
int hardware_threads();

}  // namespace a3syn
