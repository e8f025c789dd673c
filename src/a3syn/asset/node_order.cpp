#include "a3syn/asset/node_order.h"

#include <string>

#include "a3syn/core/errors.h"

namespace a3syn {

std::vector<int> topological_order(const RiggedAsset& asset) {
  const int n = static_cast<int>(asset.nodes.size());
  std::vector<int> order;
  order.reserve(n);
  // 0 = unvisited, 1 = on the current parent chain, 2 = placed.
  std::vector<int> mark(n, 0);
  for (int start = 0; start < n; ++start) {
    if (mark[start] == 2) continue;
    std::vector<int> chain;
    int v = start;
    while (v >= 0 && mark[v] == 0) {
      mark[v] = 1;
      chain.push_back(v);
      const int p = asset.nodes[v].parent;
      if (p >= n)
        throw InvalidInput("node " + std::to_string(v) + " has parent " + std::to_string(p) +
                           " out of range");
      v = p;
    }
    if (v >= 0 && mark[v] == 1)
      throw InvalidInput("node hierarchy has a cycle through node " + std::to_string(v) + " (" +
                         asset.nodes[v].name + ")");
    for (auto it = chain.rbegin(); it != chain.rend(); ++it) {
      mark[*it] = 2;
      order.push_back(*it);
    }
  }
  return order;
}

}  // namespace a3syn
