#include "a3syn/rig/forward_kinematics.h"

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
      if (p >= n) throw InvalidInput("node " + std::to_string(v) + " has parent " + std::to_string(p) + " out of range");
      v = p;
    }
    if (v >= 0 && mark[v] == 1)
      throw InvalidInput("node hierarchy has a cycle through node " + std::to_string(v) + " (" + asset.nodes[v].name + ")");
    for (auto it = chain.rbegin(); it != chain.rend(); ++it) {
      mark[*it] = 2;
      order.push_back(*it);
    }
  }
  return order;
}

std::vector<Mat4> forward_kinematics(const RiggedAsset& asset, const std::vector<int>& order,
                                     const RigState& state, const std::vector<Vec3>& rotations) {
  std::vector<Mat4> world(asset.nodes.size(), Mat4::Identity());
  if (!rotations.empty() && rotations.size() != asset.nodes.size())
    throw InvalidInput("pose has " + std::to_string(rotations.size()) + " rotations for " +
                       std::to_string(asset.nodes.size()) + " nodes");
  if (state.locals.size() != asset.nodes.size())
    throw InvalidInput("rig state has " + std::to_string(state.locals.size()) + " local transforms for " +
                       std::to_string(asset.nodes.size()) + " nodes");
  for (int i : order) {
    const Vec3 a = rotations.empty() ? Vec3::Zero() : rotations[i];
    const Mat4 L = local_matrix(state.locals[i], a);
    const int p = asset.nodes[i].parent;
    world[i] = p >= 0 ? Mat4(world[p] * L) : L;
  }
  return world;
}

}  // namespace a3syn
