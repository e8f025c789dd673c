#include "a3syn/scene/scene_sdf.h"

#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <limits>
#include <memory>
#include <mutex>
#include <sstream>
#include <thread>

#include "a3syn/core/errors.h"
#include "a3syn/core/parallel.h"
#include "a3syn/scene/boundary_edges.h"
#include "a3syn/scene/bvh.h"
#include "a3syn/scene/triangle_geometry.h"

namespace a3syn {

namespace {

std::string human_bytes(double bytes) {
  const char* units[] = {"B", "KiB", "MiB", "GiB", "TiB", "PiB"};
  int u = 0;
  while (bytes >= 1024.0 && u < 5) {
    bytes /= 1024.0;
    ++u;
  }
  std::ostringstream s;
  s.precision(bytes < 10 ? 2 : 1);
  s << std::fixed << bytes << " " << units[u];
  return s.str();
}

std::uint64_t default_max_bytes() {
  const long pages = sysconf(_SC_PHYS_PAGES);
  const long page = sysconf(_SC_PAGE_SIZE);
  if (pages <= 0 || page <= 0) return std::uint64_t{8} << 30;
  return static_cast<std::uint64_t>(pages) * static_cast<std::uint64_t>(page) / 2;
}

void check_mesh(const TriangleMesh& mesh) {
  if (mesh.triangles.empty())
    throw InvalidInput("scene has no triangles: nothing to build a distance field of");
  for (std::size_t v = 0; v < mesh.vertices.size(); ++v)
    if (!mesh.vertices[v].allFinite())
      throw InvalidInput("scene vertex " + std::to_string(v) + " is not finite (NaN or inf)");
  const int n = static_cast<int>(mesh.vertices.size());
  for (std::size_t t = 0; t < mesh.triangles.size(); ++t)
    for (int k = 0; k < 3; ++k)
      if (mesh.triangles[t][k] < 0 || mesh.triangles[t][k] >= n)
        throw InvalidInput("scene triangle " + std::to_string(t) + " has vertex index " +
                           std::to_string(mesh.triangles[t][k]) + " outside [0, " +
                           std::to_string(n) + ")");
}

// Cube of samples processed together: warm starts and the progress counter work per brick.
constexpr int kBrick = 8;

}  // namespace

std::uint64_t sdf_bytes_per_point() { return sizeof(float) + sizeof(int); }

SdfGrid sdf_grid_for(const TriangleMesh& mesh, const SdfOptions& options) {
  check_mesh(mesh);
  Vec3 lo, hi;
  int pad = 0;
  if (options.around) {
    if (!options.around->allFinite()) throw InvalidInput("sdf: --around point is not finite");
    if (!(options.radius > 0) || !std::isfinite(options.radius))
      throw InvalidInput("sdf: radius must be positive, got " + std::to_string(options.radius));
    lo = *options.around - Vec3::Constant(options.radius);
    hi = *options.around + Vec3::Constant(options.radius);
  } else {
    lo = Vec3::Constant(std::numeric_limits<double>::infinity());
    hi = -lo;
    for (const Vec3i& t : mesh.triangles)
      for (int k = 0; k < 3; ++k) {
        lo = lo.cwiseMin(mesh.vertices[static_cast<std::size_t>(t[k])]);
        hi = hi.cwiseMax(mesh.vertices[static_cast<std::size_t>(t[k])]);
      }
    pad = std::max(0, options.padding_voxels);
  }
  const Vec3 size = hi - lo;
  const double longest = size.maxCoeff();
  // A radius like 1e308 makes the box infinite, and every count below NaN.
  if (!size.allFinite())
    throw InvalidInput("sdf: the grid box is not finite (radius " + std::to_string(options.radius) +
                       "); give a smaller --radius");
  SdfGrid grid;
  if (options.voxel > 0) {
    if (!std::isfinite(options.voxel)) throw InvalidInput("sdf: voxel size is not finite");
    grid.voxel = options.voxel;
  } else {
    if (options.resolution < 2)
      throw InvalidInput("sdf: resolution must be at least 2 samples, got " +
                         std::to_string(options.resolution));
    pad = std::min(pad, (options.resolution - 2) / 2);
    if (!(longest > 0))
      throw InvalidInput("sdf: the scene is a single point; give --voxel or --around");
    grid.voxel = longest / static_cast<double>(options.resolution - 1 - 2 * pad);
  }
  double count[3];
  for (int a = 0; a < 3; ++a) {
    count[a] = std::ceil(size[a] / grid.voxel - 1e-9) + 1.0 + 2.0 * pad;
    if (options.voxel <= 0 && size[a] == longest)
      count[a] = static_cast<double>(options.resolution);
  }
  const double points = count[0] * count[1] * count[2];
  const double bytes = points * static_cast<double>(sdf_bytes_per_point());
  const std::uint64_t limit = options.max_bytes > 0 ? options.max_bytes : default_max_bytes();
  if (!(count[0] <= 2e9 && count[1] <= 2e9 && count[2] <= 2e9 &&
        bytes <= static_cast<double>(limit))) {
    std::ostringstream s;
    s.precision(0);
    s << std::fixed << "sdf: grid " << count[0] << " x " << count[1] << " x " << count[2]
      << " would need " << human_bytes(bytes) << " (" << bytes << " bytes), more than the "
      << human_bytes(static_cast<double>(limit)) << " allowed";
    throw InvalidInput(s.str());
  }
  for (int a = 0; a < 3; ++a) grid.dims[a] = static_cast<int>(count[a]);
  // Centre the grid on the box along every axis (the rounding slack split on both sides).
  const Vec3 centre = 0.5 * (lo + hi);
  grid.origin = centre - 0.5 * grid.voxel * (grid.dims - Eigen::Vector3i::Ones()).cast<double>();
  return grid;
}

namespace {

// Point-index block [lo, hi) of the grid.
struct Block {
  Eigen::Vector3i lo, hi;
  int count() const { return (hi - lo).prod(); }
};

struct SignContext {
  const SdfGrid& grid;
  const TriangleBvh& bvh;
  const BoundaryEdges& edges;
  const int* nearest;  // tree-order triangle nearest each point (grid index)
  // Per tree-order triangle clamp(w at the centroid, 0, 1/2), computed on first use (< 0:
  // not yet); racing threads store the same value, so relaxed order suffices.
  std::vector<std::atomic<double>>& threshold;
  double beta;
  std::vector<float>& values;  // magnitudes in, signed values out

  double tau(std::size_t at) const {
    const auto t = static_cast<std::size_t>(nearest[at]);
    double v = threshold[t].load(std::memory_order_relaxed);
    if (v < 0) {
      const int tt = static_cast<int>(t);
      const Vec3 centroid = (bvh.a(tt) + bvh.b(tt) + bvh.c(tt)) / 3.0;
      v = std::clamp(bvh.winding_number(centroid, beta), 0.0, 0.5);
      threshold[t].store(v, std::memory_order_relaxed);
    }
    return v;
  }
  // Whether w +- margin lies on one side of the point's threshold; inside = w > threshold.
  // Thresholds lie in [0, 1/2], so w - margin > 1/2 or w + margin <= 0 decides without one
  // (most points far inside or below zero never need their triangle's threshold).
  bool decided(double w, double margin, std::size_t at) const {
    if (w - margin > 0.5 || w + margin <= 0) return true;
    const double t = tau(at);
    return w - margin > t || w + margin <= t;
  }
  bool inside(double w, std::size_t at) const {
    if (w > 0.5) return true;
    if (w <= 0) return false;
    return w > tau(at);
  }
};

// Margin on winding numbers from the dipole far field (order 1, beta = 2 gives errors of a
// few thousandths on the scenes tested; the margin keeps block decisions on the safe side).
constexpr double kWindingMargin = 0.05;

// Signs of a block: one winding number at its centre decides the whole block when the
// surface stays clear of it (distance at the centre > half-diagonal, so no point's segment
// to the centre crosses a sheet) and w cannot drift across any point's threshold there
// (|grad w| bounded by the boundary edges). Otherwise split; small blocks go point by point.
void sign_small_block(const SignContext& c, const Block& b) {
  // Exact winding numbers at the points that need one; each other point inherits the value
  // of an exactly evaluated point of the block when the segment between them misses the
  // surface (d(p) + d(q) > |p - q|) and the boundary's gradient bound (over the whole block)
  // keeps w on the same side of q's threshold. Only exact values are passed on, so the
  // margin never accumulates.
  struct Source {
    Vec3 p;
    double w, d;
  };
  Source sources[8];
  int n_sources = 0;
  double gradient = -1;  // computed on first use
  for (int k = b.lo[2]; k < b.hi[2]; ++k)
    for (int j = b.lo[1]; j < b.hi[1]; ++j)
      for (int i = b.lo[0]; i < b.hi[0]; ++i) {
        const std::size_t at = c.grid.index(i, j, k);
        const Vec3 q = c.grid.point(i, j, k);
        const double dq = c.values[at];
        double w = 0;
        bool inherit = false;
        for (int s = 0; s < n_sources && !inherit; ++s) {
          const double len = (q - sources[s].p).norm();
          // Distances are stored as float: a relative slack well above float rounding.
          if (!(sources[s].d + dq > len * (1 + 1e-5))) continue;
          if (gradient < 0)
            gradient = c.edges.gradient_bound(
                Eigen::AlignedBox3d(c.grid.point(b.lo[0], b.lo[1], b.lo[2]),
                                    c.grid.point(b.hi[0] - 1, b.hi[1] - 1, b.hi[2] - 1)));
          const double margin = gradient * len + kWindingMargin;
          if (c.decided(sources[s].w, margin, at)) {
            inherit = true;
            w = sources[s].w;
          }
        }
        if (!inherit) {
          w = c.bvh.winding_number(q, c.beta);
          sources[n_sources++] = Source{q, w, dq};
        }
        if (c.inside(w, at)) c.values[at] = -c.values[at];
      }
}

void sign_block(const SignContext& c, const Block& b) {
  if (b.count() <= 8) {
    sign_small_block(c, b);
    return;
  }
  const Vec3 pmin = c.grid.point(b.lo[0], b.lo[1], b.lo[2]);
  const Vec3 pmax = c.grid.point(b.hi[0] - 1, b.hi[1] - 1, b.hi[2] - 1);
  const Vec3 centre = 0.5 * (pmin + pmax);
  const double r = 0.5 * (pmax - pmin).norm();
  const TriangleBvh::ClosestHit hit = c.bvh.closest_point(centre, 1.001 * r + 1e-12);
  if (hit.triangle < 0) {  // nothing within r: the block is clear of the surface
    const double gradient =
        c.edges.gradient_bound(Eigen::AlignedBox3d(pmin, pmax), 0.5 / std::max(r, 1e-300));
    if (std::isfinite(gradient)) {
      const double w = c.bvh.winding_number(centre, c.beta);
      const double margin = gradient * r + kWindingMargin;
      bool decided = true;
      for (int k = b.lo[2]; k < b.hi[2] && decided; ++k)
        for (int j = b.lo[1]; j < b.hi[1] && decided; ++j)
          for (int i = b.lo[0]; i < b.hi[0]; ++i) {
            if (!c.decided(w, margin, c.grid.index(i, j, k))) {
              decided = false;
              break;
            }
          }
      if (decided) {
        for (int k = b.lo[2]; k < b.hi[2]; ++k)
          for (int j = b.lo[1]; j < b.hi[1]; ++j)
            for (int i = b.lo[0]; i < b.hi[0]; ++i) {
              const std::size_t at = c.grid.index(i, j, k);
              if (c.inside(w, at)) c.values[at] = -c.values[at];
            }
        return;
      }
    }
  }
  // Split every axis longer than one sample in two.
  const Eigen::Vector3i mid = (b.lo + b.hi) / 2;
  for (int child = 0; child < 8; ++child) {
    Block sub = b;
    bool empty = false;
    for (int a = 0; a < 3; ++a) {
      const bool upper = (child >> a) & 1;
      if (b.hi[a] - b.lo[a] < 2) {
        if (upper) empty = true;
        continue;
      }
      if (upper)
        sub.lo[a] = mid[a];
      else
        sub.hi[a] = mid[a];
    }
    if (!empty) sign_block(c, sub);
  }
}

}  // namespace

// Everything a grid needs: its values and, until every brick is computed, what computes them.
// A brick's values depend on its own points only (warm starts and sign blocks stay inside
// it; the per-triangle thresholds are the same whoever computes them), so bricks may be
// computed in any order, by any thread, with the values of an eager build.
struct SceneSdf::Store {
  SdfGrid grid;
  std::vector<float> values;
  // Lazy part: bricks of kBrick^3 points, x fastest.
  Eigen::Vector3i bricks = Eigen::Vector3i::Zero();
  TriangleBvh bvh;
  BoundaryEdges edges;
  double beta = 2.0;
  std::unique_ptr<int[]> nearest;  // per point, written with its brick's distances
  // Per tree-order triangle clamp(w at the centroid, 0, 1/2), computed on first use (< 0:
  // not yet); racing threads store the same value, so relaxed order suffices.
  std::vector<std::atomic<double>> threshold;
  std::unique_ptr<std::atomic<bool>[]> ready;  // per brick
  std::atomic<std::size_t> remaining{0};
  std::atomic<std::int64_t> nanoseconds{0};  // spent in compute(), summed over threads
  // One lock per brick: with 64 striped locks (brick % 64), the two halves of a parallel_for
  // over 4096 bricks met on the same lock at every step and the eager build ran at ~1.1 cores.
  std::unique_ptr<std::mutex[]> locks;

  std::size_t brick_count() const {
    return static_cast<std::size_t>(bricks[0]) * static_cast<std::size_t>(bricks[1]) *
           static_cast<std::size_t>(bricks[2]);
  }
  std::size_t brick_index(int bi, int bj, int bk) const {
    return (static_cast<std::size_t>(bk) * static_cast<std::size_t>(bricks[1]) +
            static_cast<std::size_t>(bj)) *
               static_cast<std::size_t>(bricks[0]) +
           static_cast<std::size_t>(bi);
  }
  Block block(std::size_t brick) const {
    const std::size_t bx = static_cast<std::size_t>(bricks[0]);
    const std::size_t by = static_cast<std::size_t>(bricks[1]);
    Block b;
    b.lo = Eigen::Vector3i(static_cast<int>(brick % bx), static_cast<int>((brick / bx) % by),
                           static_cast<int>(brick / (bx * by))) *
           kBrick;
    b.hi = (b.lo + Eigen::Vector3i::Constant(kBrick)).cwiseMin(grid.dims);
    return b;
  }
  bool is_ready(std::size_t brick) const { return ready[brick].load(std::memory_order_acquire); }
  void ensure(std::size_t brick) {
    if (!is_ready(brick)) fill(brick);
  }
  void fill(std::size_t brick);  // the slow path, out of line
  //! The bricks holding the cell with this lowest corner (corner >= 0): its own, and where
  //! the corner is a brick's last point along an axis, the next brick along it too.
  void ensure_cell(const int (&corner)[3], const std::size_t (&step)[3]) {
    unsigned lo[3], hi[3];
    bool one = true;
    for (int a = 0; a < 3; ++a) {
      const unsigned c = static_cast<unsigned>(corner[a]);
      lo[a] = c / kBrick;
      hi[a] = (c + (step[a] != 0 ? 1u : 0u)) / kBrick;
      one = one && hi[a] == lo[a];
    }
    if (one) {  // 7 cells in 8 along each axis
      ensure(
          brick_index(static_cast<int>(lo[0]), static_cast<int>(lo[1]), static_cast<int>(lo[2])));
      return;
    }
    for (unsigned bk = lo[2]; bk <= hi[2]; ++bk)
      for (unsigned bj = lo[1]; bj <= hi[1]; ++bj)
        for (unsigned bi = lo[0]; bi <= hi[0]; ++bi)
          ensure(brick_index(static_cast<int>(bi), static_cast<int>(bj), static_cast<int>(bk)));
  }
  void compute(const Block& b) {
    // 1. Exact unsigned distance and nearest triangle at every point. Scanning the brick in
    // order, the previous point's nearest triangle gives a tight starting bound.
    int warm = -1;
    for (int k = b.lo[2]; k < b.hi[2]; ++k)
      for (int j = b.lo[1]; j < b.hi[1]; ++j)
        for (int i = b.lo[0]; i < b.hi[0]; ++i) {
          const Vec3 p = grid.point(i, j, k);
          double bound = std::numeric_limits<double>::infinity();
          if (warm >= 0)
            bound = std::sqrt(closest_point_on_triangle(p, bvh.a(warm), bvh.b(warm), bvh.c(warm))) *
                        (1 + 1e-12) +
                    1e-300;
          TriangleBvh::ClosestHit hit = bvh.closest_point(p, bound);
          if (hit.tree_triangle < 0) hit = bvh.closest_point(p);
          warm = hit.tree_triangle;
          const std::size_t at = grid.index(i, j, k);
          values[at] = static_cast<float>(hit.distance);
          nearest[at] = hit.tree_triangle;
        }
    // 2. Signs, block by block (thresholds of the nearest triangles computed as needed).
    const SignContext context{grid, bvh, edges, nearest.get(), threshold, beta, values};
    sign_block(context, b);
  }
};

void SceneSdf::Store::fill(std::size_t brick) {
  std::lock_guard<std::mutex> lock(locks[brick]);
  if (ready[brick].load(std::memory_order_relaxed)) return;
  const auto t0 = std::chrono::steady_clock::now();
  compute(block(brick));
  nanoseconds.fetch_add(
      std::chrono::duration_cast<std::chrono::nanoseconds>(std::chrono::steady_clock::now() - t0)
          .count(),
      std::memory_order_relaxed);
  ready[brick].store(true, std::memory_order_release);
  remaining.fetch_sub(1, std::memory_order_acq_rel);
}

SceneSdf::SceneSdf(const SdfGrid& grid, std::vector<float> values)
    : grid_(grid), store_(std::make_shared<Store>()) {
  if (values.size() != grid_.point_count())
    throw InvalidInput("sdf: " + std::to_string(values.size()) + " values for a grid of " +
                       std::to_string(grid_.point_count()) + " points");
  store_->grid = grid;
  store_->values = std::move(values);
  set_view();
}

SceneSdf::SceneSdf(std::shared_ptr<Store> store, bool lazy)
    : grid_(store->grid), store_(std::move(store)), lazy_(lazy) {
  set_view();
}

bool SceneSdf::complete() const {
  return !lazy_ || store_->remaining.load(std::memory_order_acquire) == 0;
}

std::size_t SceneSdf::brick_count() const {
  if (!store_) return 0;
  Eigen::Vector3i n;
  for (int a = 0; a < 3; ++a) n[a] = (grid_.dims[a] + kBrick - 1) / kBrick;
  return static_cast<std::size_t>(n[0]) * static_cast<std::size_t>(n[1]) *
         static_cast<std::size_t>(n[2]);
}

std::size_t SceneSdf::computed_bricks() const {
  return brick_count() - (store_ ? store_->remaining.load(std::memory_order_acquire) : 0);
}

double SceneSdf::brick_seconds() const {
  return store_ ? 1e-9 * static_cast<double>(store_->nanoseconds.load(std::memory_order_relaxed))
                : 0.0;
}

const std::vector<float>& SceneSdf::values() const {
  static const std::vector<float> none;
  if (!store_) return none;
  if (!complete()) {
    Store& s = *store_;
    parallel_for(s.brick_count(), [&](std::size_t b0, std::size_t b1) {
      for (std::size_t b = b0; b < b1; ++b) s.ensure(b);
    });
  }
  return store_->values;
}

float SceneSdf::at(int i, int j, int k) const {
  if (!complete()) store_->ensure(store_->brick_index(i / kBrick, j / kBrick, k / kBrick));
  return store_->values[grid_.index(i, j, k)];
}

void SceneSdf::set_view() {
  if (store_->values.empty()) return;
  view_.values = store_->values.data();
  for (int a = 0; a < 3; ++a) {
    view_.dims[a] = grid_.dims[a];
    view_.inv_cell[a] = grid_.dims[a] > 1 ? 1.0 / grid_.voxel : 0.0;
  }
  view_.lo = grid_.origin;
  view_.hi = grid_.max_corner();
}

TrilinearGrid<float> SceneSdf::sampler() const {
  if (!store_) return {};
  values();
  return view_;
}

double SceneSdf::sample(const Vec3& p) const {
  if (!view_.values) return std::numeric_limits<double>::infinity();
  if (complete()) return trilinear_sample(view_, p, nullptr);
  Store& s = *store_;
  return trilinear_sample(view_, p, nullptr, [&s](const int(&c)[3], const std::size_t(&step)[3]) {
    s.ensure_cell(c, step);
  });
}

double SceneSdf::sample(const Vec3& p, Vec3& gradient) const {
  gradient.setZero();
  if (!view_.values) return std::numeric_limits<double>::infinity();
  if (complete()) return trilinear_sample(view_, p, &gradient);
  Store& s = *store_;
  return trilinear_sample(view_, p, &gradient, [&s](const int(&c)[3], const std::size_t(&step)[3]) {
    s.ensure_cell(c, step);
  });
}

void SceneSdf::values(std::span<const Vec3> points, std::span<double> values) const {
  if (!view_.values) {
    std::fill(values.begin(), values.end(), std::numeric_limits<double>::infinity());
    return;
  }
  if (complete()) return trilinear_values(view_, points, values);
  Store& s = *store_;
  trilinear_values(view_, points, values,
                   [&s](const int(&c)[3], const std::size_t(&step)[3]) { s.ensure_cell(c, step); });
}

double SceneSdf::lipschitz_bound() const {
  if (!view_.values) return 1.0;
  if (complete()) return trilinear_lipschitz(view_);
  // The largest sample difference along each axis (trilinear_lipschitz's edge slopes).
  // Between two points a voxel h apart with the same sign it is at most h (distances are
  // 1-Lipschitz); across a sign flip it is d(p) + d(q) <= 2 min(d(p), d(q)) + h. So an edge
  // with a point in a brick not computed yet differs by at most 2 dmax + h, where dmax bounds
  // the distance in that brick: d(centre) + half its diagonal.
  const Store& s = *store_;
  const double h = grid_.voxel;
  double edge[3] = {0, 0, 0};
  double pending = 0;  // bound of the edges that touch a brick not computed
  const std::size_t nb = s.brick_count();
  for (std::size_t brick = 0; brick < nb; ++brick) {
    const Block b = s.block(brick);
    if (!s.is_ready(brick)) {
      const Vec3 pmin = grid_.point(b.lo[0], b.lo[1], b.lo[2]);
      const Vec3 pmax = grid_.point(b.hi[0] - 1, b.hi[1] - 1, b.hi[2] - 1);
      const double r = 0.5 * (pmax - pmin).norm();
      const double dmax = s.bvh.closest_point(0.5 * (pmin + pmax)).distance + r;
      pending = std::max(pending, 2 * dmax + h);
      continue;
    }
    // Edges from this brick's points to their +axis neighbours in computed bricks.
    for (int k = b.lo[2]; k < b.hi[2]; ++k)
      for (int j = b.lo[1]; j < b.hi[1]; ++j)
        for (int i = b.lo[0]; i < b.hi[0]; ++i) {
          const double v = s.values[grid_.index(i, j, k)];
          for (int a = 0; a < 3; ++a) {
            int q[3] = {i, j, k};
            if (++q[a] >= grid_.dims[a]) continue;
            if (q[a] >= b.hi[a] &&
                !s.is_ready(s.brick_index(q[0] / kBrick, q[1] / kBrick, q[2] / kBrick)))
              continue;  // counted with that brick's bound
            const double w = s.values[grid_.index(q[0], q[1], q[2])];
            edge[a] = std::max(edge[a], std::abs(w - v));
          }
        }
  }
  // Float values: the bound's own slack for their rounding (relative, well above it).
  pending *= 1 + 1e-6;
  double sum = 0;
  for (int a = 0; a < 3; ++a) {
    const double L = (grid_.dims[a] > 1 ? 1.0 / h : 0.0) * std::max(edge[a], pending);
    sum += L * L;
  }
  return std::sqrt(sum) * (1.0 + 1e-5) + 1.0;
}

void SceneSdf::compute_ball(const Vec3& centre, double radius) const {
  if (complete()) return;
  Store& s = *store_;
  std::vector<std::size_t> todo;
  for (std::size_t brick = 0; brick < s.brick_count(); ++brick) {
    // Cells with a corner in the brick: its points' box grown by a voxel.
    const Block b = s.block(brick);
    const Vec3 grow = Vec3::Constant(grid_.voxel);
    const Eigen::AlignedBox3d box(grid_.point(b.lo[0], b.lo[1], b.lo[2]) - grow,
                                  grid_.point(b.hi[0] - 1, b.hi[1] - 1, b.hi[2] - 1) + grow);
    if (!s.is_ready(brick) && box.squaredExteriorDistance(centre) <= radius * radius)
      todo.push_back(brick);
  }
  parallel_for(todo.size(), [&](std::size_t b0, std::size_t b1) {
    for (std::size_t t = b0; t < b1; ++t) s.ensure(todo[t]);
  });
}

SceneSdf build_scene_sdf(const TriangleMesh& mesh, const SdfOptions& options,
                         const ProgressFn& progress) {
  auto store = std::make_shared<SceneSdf::Store>();
  SceneSdf::Store& s = *store;
  s.grid = sdf_grid_for(mesh, options);
  s.bvh = TriangleBvh(mesh.vertices, mesh.triangles);
  s.edges = BoundaryEdges(mesh.vertices, mesh.triangles);
  s.beta = options.winding_beta;
  s.values.resize(s.grid.point_count());
  s.nearest.reset(new int[s.grid.point_count()]);
  s.threshold = std::vector<std::atomic<double>>(s.bvh.triangle_count());
  for (auto& t : s.threshold) t.store(-1.0, std::memory_order_relaxed);
  for (int a = 0; a < 3; ++a) s.bricks[a] = (s.grid.dims[a] + kBrick - 1) / kBrick;
  const std::size_t bricks = s.brick_count();
  s.ready.reset(new std::atomic<bool>[bricks]);
  for (std::size_t b = 0; b < bricks; ++b) s.ready[b].store(false, std::memory_order_relaxed);
  s.locks.reset(new std::mutex[bricks]);
  s.remaining.store(bricks, std::memory_order_release);
  if (options.lazy) return SceneSdf(store, true);

  // Progress from the calling thread only (the callback need not be thread-safe).
  std::atomic<std::size_t> done{0};
  const std::thread::id caller = std::this_thread::get_id();
  if (progress) progress(0.0, "sdf");
  parallel_for(bricks, [&](std::size_t b0, std::size_t b1) {
    for (std::size_t brick = b0; brick < b1; ++brick) {
      s.ensure(brick);
      const std::size_t n = ++done;
      if (progress && std::this_thread::get_id() == caller)
        progress(static_cast<double>(n) / static_cast<double>(bricks), "sdf");
    }
  });
  if (progress) progress(1.0, "sdf");
  // Complete: what computed the bricks is no longer needed.
  s.nearest.reset();
  std::vector<std::atomic<double>>().swap(s.threshold);
  s.bvh = TriangleBvh();
  s.edges = BoundaryEdges();
  return SceneSdf(store, false);
}

}  // namespace a3syn
