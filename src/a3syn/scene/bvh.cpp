#include "a3syn/scene/bvh.h"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "a3syn/scene/triangle_geometry.h"

namespace a3syn {

namespace {

double box_distance2(const Eigen::AlignedBox3d& box, const Vec3& p) {
  const Vec3 d = (box.min() - p).cwiseMax(p - box.max()).cwiseMax(0.0);
  return d.squaredNorm();
}

// Slab test; returns the entry distance or +inf.
double ray_box(const Eigen::AlignedBox3d& box, const Vec3& o, const Vec3& inv_dir, double t_min,
               double t_max) {
  for (int k = 0; k < 3; ++k) {
    double t0 = (box.min()[k] - o[k]) * inv_dir[k];
    double t1 = (box.max()[k] - o[k]) * inv_dir[k];
    if (t0 > t1) std::swap(t0, t1);
    if (!(t0 <= t_max && t1 >= t_min)) {
      // NaN from 0 * inf (ray in the slab's plane) counts as inside the slab.
      if (std::isnan(t0) || std::isnan(t1)) continue;
      return std::numeric_limits<double>::infinity();
    }
    t_min = std::max(t_min, t0);
    t_max = std::min(t_max, t1);
  }
  return t_min;
}

}  // namespace

TriangleBvh::TriangleBvh(const std::vector<Vec3>& V, const std::vector<Vec3i>& F, int leaf_size) {
  const int n = static_cast<int>(F.size());
  order_.resize(F.size());
  std::vector<Vec3> centroids(F.size());
  for (int i = 0; i < n; ++i) {
    order_[static_cast<std::size_t>(i)] = i;
    const Vec3i& f = F[static_cast<std::size_t>(i)];
    centroids[static_cast<std::size_t>(i)] =
        (V[static_cast<std::size_t>(f[0])] + V[static_cast<std::size_t>(f[1])] +
         V[static_cast<std::size_t>(f[2])]) /
        3.0;
  }
  a_.resize(F.size());
  b_.resize(F.size());
  c_.resize(F.size());
  auto corners = [&](int i, Vec3& a, Vec3& b, Vec3& c) {
    const Vec3i& f = F[static_cast<std::size_t>(i)];
    a = V[static_cast<std::size_t>(f[0])];
    b = V[static_cast<std::size_t>(f[1])];
    c = V[static_cast<std::size_t>(f[2])];
  };
  if (n == 0) return;
  nodes_.reserve(
      2 * static_cast<std::size_t>(n) / static_cast<std::size_t>(std::max(1, leaf_size)) + 2);
  // Corners first (build reads them for boxes and moments), then reorder with the tree.
  std::vector<Vec3> A(F.size()), B(F.size()), C(F.size());
  for (int i = 0; i < n; ++i)
    corners(i, A[static_cast<std::size_t>(i)], B[static_cast<std::size_t>(i)],
            C[static_cast<std::size_t>(i)]);
  a_ = std::move(A);
  b_ = std::move(B);
  c_ = std::move(C);
  build(0, n, std::max(1, leaf_size), centroids, 0);
  // order_ now lists input indices in tree order; permute corners into tree order.
  std::vector<Vec3> ta(F.size()), tb(F.size()), tc(F.size());
  for (int t = 0; t < n; ++t) {
    const auto s = static_cast<std::size_t>(order_[static_cast<std::size_t>(t)]);
    ta[static_cast<std::size_t>(t)] = a_[s];
    tb[static_cast<std::size_t>(t)] = b_[s];
    tc[static_cast<std::size_t>(t)] = c_[s];
  }
  a_ = std::move(ta);
  b_ = std::move(tb);
  c_ = std::move(tc);
  centroid_.resize(F.size());
  area_normal_.resize(F.size());
  radius2_.resize(F.size());
  for (std::size_t t = 0; t < F.size(); ++t) {
    centroid_[t] = (a_[t] + b_[t] + c_[t]) / 3.0;
    area_normal_[t] = 0.5 * (b_[t] - a_[t]).cross(c_[t] - a_[t]);
    radius2_[t] =
        std::max({(a_[t] - centroid_[t]).squaredNorm(), (b_[t] - centroid_[t]).squaredNorm(),
                  (c_[t] - centroid_[t]).squaredNorm()});
  }
}

// Over 80 lines on purpose: the binned-SAH split is one hot recursive loop over the same
// bins and centroid ranges, clearer whole.
int TriangleBvh::build(int first, int count, int leaf_size, std::vector<Vec3>& centroids,
                       int depth) {
  const int index = static_cast<int>(nodes_.size());
  nodes_.emplace_back();
  Node node;
  node.box.setEmpty();
  Eigen::AlignedBox3d cbox;
  cbox.setEmpty();
  double area = 0;
  Vec3 weighted = Vec3::Zero(), plain = Vec3::Zero();
  for (int i = first; i < first + count; ++i) {
    const auto s = static_cast<std::size_t>(order_[static_cast<std::size_t>(i)]);
    node.box.extend(a_[s]);
    node.box.extend(b_[s]);
    node.box.extend(c_[s]);
    cbox.extend(centroids[s]);
    const Vec3 an = 0.5 * (b_[s] - a_[s]).cross(c_[s] - a_[s]);
    node.normal_area += an;
    const double ar = an.norm();
    area += ar;
    weighted += ar * centroids[s];
    plain += centroids[s];
  }
  node.center = area > 0 ? Vec3(weighted / area) : Vec3(plain / count);
  for (int i = first; i < first + count; ++i) {
    const auto s = static_cast<std::size_t>(order_[static_cast<std::size_t>(i)]);
    const Vec3 an = 0.5 * (b_[s] - a_[s]).cross(c_[s] - a_[s]);
    node.moment += an * (centroids[s] - node.center).transpose();
    node.radius = std::max({node.radius, (a_[s] - node.center).norm(), (b_[s] - node.center).norm(),
                            (c_[s] - node.center).norm()});
  }
  if (count <= leaf_size) {
    node.first = first;
    node.count = count;
    nodes_[static_cast<std::size_t>(index)] = node;
    return index;
  }
  // Binned surface-area heuristic on the triangles' boxes: it keeps large triangles (floors,
  // walls) apart from small clutter, so nodes stay tight for both distance pruning and the
  // winding number's far-field test. Median split past a depth cap bounds the stack depth.
  int mid = -1;
  int axis = 0;
  cbox.sizes().maxCoeff(&axis);
  if (depth < 48) {
    constexpr int kBins = 16;
    double best_cost = std::numeric_limits<double>::infinity();
    int best_axis = -1, best_split = -1;
    for (int ax = 0; ax < 3; ++ax) {
      const double lo = cbox.min()[ax], extent = cbox.max()[ax] - lo;
      if (!(extent > 0)) continue;
      Eigen::AlignedBox3d bin_box[kBins];
      int bin_count[kBins] = {};
      for (auto& bb : bin_box) bb.setEmpty();
      for (int i = first; i < first + count; ++i) {
        const auto s = static_cast<std::size_t>(order_[static_cast<std::size_t>(i)]);
        const int bin =
            std::min(kBins - 1, static_cast<int>((centroids[s][ax] - lo) / extent * kBins));
        ++bin_count[bin];
        bin_box[bin].extend(a_[s]);
        bin_box[bin].extend(b_[s]);
        bin_box[bin].extend(c_[s]);
      }
      double right_area[kBins];
      int right_count[kBins];
      Eigen::AlignedBox3d acc;
      acc.setEmpty();
      int n = 0;
      for (int bin = kBins - 1; bin > 0; --bin) {
        acc.extend(bin_box[bin]);
        n += bin_count[bin];
        const Vec3 e = acc.isEmpty() ? Vec3::Zero() : Vec3(acc.sizes());
        right_area[bin] = e.x() * e.y() + e.y() * e.z() + e.z() * e.x();
        right_count[bin] = n;
      }
      acc.setEmpty();
      n = 0;
      for (int split = 1; split < kBins; ++split) {
        acc.extend(bin_box[split - 1]);
        n += bin_count[split - 1];
        if (n == 0 || right_count[split] == 0) continue;
        const Vec3 e = acc.sizes();
        const double cost = (e.x() * e.y() + e.y() * e.z() + e.z() * e.x()) * n +
                            right_area[split] * right_count[split];
        if (cost < best_cost) {
          best_cost = cost;
          best_axis = ax;
          best_split = split;
        }
      }
    }
    if (best_axis >= 0) {
      const double lo = cbox.min()[best_axis], extent = cbox.max()[best_axis] - lo;
      auto it = std::partition(order_.begin() + first, order_.begin() + first + count, [&](int t) {
        const auto s = static_cast<std::size_t>(t);
        return std::min(kBins - 1, static_cast<int>((centroids[s][best_axis] - lo) / extent *
                                                    kBins)) < best_split;
      });
      mid = static_cast<int>(it - order_.begin());
      if (mid == first || mid == first + count) mid = -1;
    }
  }
  if (mid < 0) {
    mid = first + count / 2;
    auto begin = order_.begin() + first;
    std::nth_element(begin, order_.begin() + mid, begin + count, [&](int x, int y) {
      return centroids[static_cast<std::size_t>(x)][axis] <
             centroids[static_cast<std::size_t>(y)][axis];
    });
  }
  node.count = 0;
  nodes_[static_cast<std::size_t>(index)] = node;
  const int left = build(first, mid - first, leaf_size, centroids, depth + 1);
  const int right = build(mid, first + count - mid, leaf_size, centroids, depth + 1);
  nodes_[static_cast<std::size_t>(index)].first = left;
  nodes_[static_cast<std::size_t>(index)].right = right;
  return index;
}

TriangleBvh::ClosestHit TriangleBvh::closest_point(const Vec3& p, double max_distance) const {
  ClosestHit hit;
  if (nodes_.empty()) return hit;
  double best2 = max_distance * max_distance;
  int best = -1;
  Vec3 best_point = Vec3::Zero();
  int stack[256];
  int top = 0;
  stack[top++] = 0;
  while (top > 0) {
    const Node& node = nodes_[static_cast<std::size_t>(stack[--top])];
    if (box_distance2(node.box, p) > best2) continue;
    if (node.count > 0) {
      for (int t = node.first; t < node.first + node.count; ++t) {
        Vec3 q;
        const double d2 = closest_point_on_triangle(p, a(t), b(t), c(t), &q);
        if (d2 < best2 || (best < 0 && d2 <= best2)) {
          best2 = d2;
          best = t;
          best_point = q;
        }
      }
      continue;
    }
    const double dl = box_distance2(nodes_[static_cast<std::size_t>(node.first)].box, p);
    const double dr = box_distance2(nodes_[static_cast<std::size_t>(node.right)].box, p);
    // Nearer child on top of the stack so it shrinks best2 first.
    if (dl < dr) {
      stack[top++] = node.right;
      stack[top++] = node.first;
    } else {
      stack[top++] = node.first;
      stack[top++] = node.right;
    }
  }
  if (best >= 0) {
    hit.distance = std::sqrt(best2);
    hit.point = best_point;
    hit.triangle = input_index(best);
    hit.tree_triangle = best;
  }
  return hit;
}

TriangleBvh::RayHit TriangleBvh::intersect_ray(const Vec3& origin, const Vec3& dir, double t_min,
                                               double t_max) const {
  RayHit hit;
  if (nodes_.empty()) return hit;
  const Vec3 inv_dir = dir.cwiseInverse();
  int stack[256];
  int top = 0;
  stack[top++] = 0;
  while (top > 0) {
    const Node& node = nodes_[static_cast<std::size_t>(stack[--top])];
    if (!std::isfinite(ray_box(node.box, origin, inv_dir, t_min, t_max))) continue;
    if (node.count > 0) {
      for (int t = node.first; t < node.first + node.count; ++t) {
        const double s = ray_triangle(origin, dir, a(t), b(t), c(t), t_min, t_max);
        if (s >= 0) {
          t_max = s;
          hit.t = s;
          hit.triangle = input_index(t);
        }
      }
      continue;
    }
    stack[top++] = node.first;
    stack[top++] = node.right;
  }
  return hit;
}

void TriangleBvh::triangles_within(const Vec3& p, double radius, std::vector<int>& out) const {
  if (nodes_.empty()) return;
  const double r2 = radius * radius;
  int stack[256];
  int top = 0;
  stack[top++] = 0;
  while (top > 0) {
    const Node& node = nodes_[static_cast<std::size_t>(stack[--top])];
    if (box_distance2(node.box, p) > r2) continue;
    if (node.count > 0) {
      for (int t = node.first; t < node.first + node.count; ++t)
        if (closest_point_on_triangle(p, a(t), b(t), c(t)) <= r2) out.push_back(t);
      continue;
    }
    stack[top++] = node.first;
    stack[top++] = node.right;
  }
}

double TriangleBvh::winding_number(const Vec3& p, double beta) const {
  if (nodes_.empty()) return 0.0;
  double sum = 0;  // of solid angles; dipoles enter as area integrals of (x - p).n / r^3
  int stack[256];
  int top = 0;
  stack[top++] = 0;
  while (top > 0) {
    const Node& node = nodes_[static_cast<std::size_t>(stack[--top])];
    const Vec3 d = node.center - p;
    const double r2 = d.squaredNorm();
    if (r2 > beta * beta * node.radius * node.radius) {
      // integral of f(x).n with f(x) = (x - p) / |x - p|^3 expanded at the centre:
      // f(c).N + J_f(c) : M with J_f = I / r^3 - 3 d d^T / r^5.
      const double r = std::sqrt(r2);
      const double inv3 = 1.0 / (r2 * r);
      sum += d.dot(node.normal_area) * inv3 + node.moment.trace() * inv3 -
             3.0 * d.dot(node.moment * d) * inv3 / r2;
      continue;
    }
    if (node.count > 0) {
      const double beta2 = beta * beta;
      for (int t = node.first; t < node.first + node.count; ++t) {
        const auto s = static_cast<std::size_t>(t);
        const Vec3 e = centroid_[s] - p;
        const double e2 = e.squaredNorm();
        // The first moment about its own centroid vanishes: the dipole is second-order.
        if (e2 > beta2 * radius2_[s])
          sum += e.dot(area_normal_[s]) / (e2 * std::sqrt(e2));
        else
          sum += triangle_solid_angle_fast(p, a(t), b(t), c(t));
      }
      continue;
    }
    stack[top++] = node.first;
    stack[top++] = node.right;
  }
  return sum / (4.0 * std::numbers::pi);
}

}  // namespace a3syn
