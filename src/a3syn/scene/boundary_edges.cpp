#include "a3syn/scene/boundary_edges.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <numbers>
#include <numeric>
#include <unordered_map>

namespace a3syn {

namespace {

struct PositionHash {
  std::size_t operator()(const Vec3& p) const {
    std::size_t h = 1469598103934665603ull;
    for (int k = 0; k < 3; ++k) {
      double v = p[k] == 0 ? 0.0 : p[k];  // +0 and -0 are one position
      std::uint64_t bits;
      std::memcpy(&bits, &v, sizeof(bits));
      h = (h ^ bits) * 1099511628211ull;
    }
    return h;
  }
};
struct PositionEqual {
  bool operator()(const Vec3& a, const Vec3& b) const { return a == b; }
};

}  // namespace

BoundaryEdges::BoundaryEdges(const std::vector<Vec3>& V, const std::vector<Vec3i>& F) {
  std::unordered_map<Vec3, int, PositionHash, PositionEqual> ids;
  ids.reserve(V.size());
  std::vector<int> id(V.size());
  std::vector<Vec3> position;
  for (std::size_t v = 0; v < V.size(); ++v) {
    auto [it, added] = ids.emplace(V[v], static_cast<int>(position.size()));
    if (added) position.push_back(V[v]);
    id[v] = it->second;
  }
  std::unordered_map<std::uint64_t, int> net;
  net.reserve(F.size() * 3);
  for (const Vec3i& f : F)
    for (int k = 0; k < 3; ++k) {
      const int a = id[static_cast<std::size_t>(f[k])],
                b = id[static_cast<std::size_t>(f[(k + 1) % 3])];
      if (a == b) continue;
      const std::uint64_t key = (static_cast<std::uint64_t>(std::min(a, b)) << 32) |
                                static_cast<std::uint32_t>(std::max(a, b));
      net[key] += a < b ? 1 : -1;
    }
  for (const auto& [key, m] : net) {
    if (m == 0) continue;
    const Vec3& a = position[static_cast<std::size_t>(key >> 32)];
    const Vec3& b = position[static_cast<std::size_t>(key & 0xffffffffu)];
    p0_.push_back(a);
    p1_.push_back(b);
    weight_.push_back(std::abs(m) * (b - a).norm());
  }
  if (!p0_.empty()) build(0, static_cast<int>(p0_.size()));
}

int BoundaryEdges::build(int first, int count) {
  const int index = static_cast<int>(nodes_.size());
  nodes_.emplace_back();
  Node node;
  node.box.setEmpty();
  for (int i = first; i < first + count; ++i) {
    node.box.extend(p0_[static_cast<std::size_t>(i)]);
    node.box.extend(p1_[static_cast<std::size_t>(i)]);
    node.length += weight_[static_cast<std::size_t>(i)];
  }
  if (count <= 4) {
    node.first = first;
    node.count = count;
    nodes_[static_cast<std::size_t>(index)] = node;
    return index;
  }
  int axis = 0;
  node.box.sizes().maxCoeff(&axis);
  std::vector<int> order(static_cast<std::size_t>(count));
  std::iota(order.begin(), order.end(), first);
  const int half = count / 2;
  std::nth_element(order.begin(), order.begin() + half, order.end(), [&](int x, int y) {
    return p0_[static_cast<std::size_t>(x)][axis] + p1_[static_cast<std::size_t>(x)][axis] <
           p0_[static_cast<std::size_t>(y)][axis] + p1_[static_cast<std::size_t>(y)][axis];
  });
  std::vector<Vec3> q0, q1;
  std::vector<double> w;
  for (int i : order) {
    q0.push_back(p0_[static_cast<std::size_t>(i)]);
    q1.push_back(p1_[static_cast<std::size_t>(i)]);
    w.push_back(weight_[static_cast<std::size_t>(i)]);
  }
  std::copy(q0.begin(), q0.end(), p0_.begin() + first);
  std::copy(q1.begin(), q1.end(), p1_.begin() + first);
  std::copy(w.begin(), w.end(), weight_.begin() + first);
  nodes_[static_cast<std::size_t>(index)] = node;
  const int left = build(first, half);
  const int right = build(first + half, count - half);
  nodes_[static_cast<std::size_t>(index)].first = left;
  nodes_[static_cast<std::size_t>(index)].right = right;
  return index;
}

double BoundaryEdges::gradient_bound(const Eigen::AlignedBox3d& box, double cap) const {
  if (nodes_.empty()) return 0.0;
  const double inv4pi = 1.0 / (4.0 * std::numbers::pi);
  double sum = 0;
  int stack[128];
  int top = 0;
  stack[top++] = 0;
  while (top > 0) {
    const Node& node = nodes_[static_cast<std::size_t>(stack[--top])];
    const double dist = box.exteriorDistance(node.box);
    // A node far compared to its size is lumped: every edge in it is at least dist away.
    if (dist > 0 && (node.count > 0 || node.box.diagonal().norm() < dist)) {
      sum += node.length * inv4pi / (dist * dist);
      if (sum > cap) return std::numeric_limits<double>::infinity();
      continue;
    }
    if (node.count > 0) {
      // A leaf touching the box: per edge, segment-to-box distance is at least the distance
      // between the box and the edge's own box.
      for (int e = node.first; e < node.first + node.count; ++e) {
        Eigen::AlignedBox3d eb(p0_[static_cast<std::size_t>(e)]);
        eb.extend(p1_[static_cast<std::size_t>(e)]);
        const double d = box.exteriorDistance(eb);
        if (!(d > 0)) return std::numeric_limits<double>::infinity();
        sum += weight_[static_cast<std::size_t>(e)] * inv4pi / (d * d);
      }
      if (sum > cap) return std::numeric_limits<double>::infinity();
      continue;
    }
    stack[top++] = node.first;
    stack[top++] = node.right;
  }
  return sum;
}

}  // namespace a3syn
