#include "a3syn/scene/scene_sdf.h"

#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cmath>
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

SceneSdf::SceneSdf(const SdfGrid& grid, std::vector<float> values)
    : grid_(grid), values_(std::move(values)) {
  if (values_.size() != grid_.point_count())
    throw InvalidInput("sdf: " + std::to_string(values_.size()) + " values for a grid of " +
                       std::to_string(grid_.point_count()) + " points");
}

TrilinearGrid<float> SceneSdf::sampler() const {
  TrilinearGrid<float> g;
  g.values = values_.data();
  for (int a = 0; a < 3; ++a) {
    g.dims[a] = grid_.dims[a];
    g.inv_cell[a] = grid_.dims[a] > 1 ? 1.0 / grid_.voxel : 0.0;
  }
  g.lo = grid_.origin;
  g.hi = grid_.max_corner();
  return g;
}

double SceneSdf::sample(const Vec3& p) const {
  if (values_.empty()) return std::numeric_limits<double>::infinity();
  return trilinear_sample(sampler(), p, nullptr);
}

double SceneSdf::sample(const Vec3& p, Vec3& gradient) const {
  gradient.setZero();
  if (values_.empty()) return std::numeric_limits<double>::infinity();
  return trilinear_sample(sampler(), p, &gradient);
}

void SceneSdf::values(std::span<const Vec3> points, std::span<double> values) const {
  if (values_.empty()) {
    std::fill(values.begin(), values.end(), std::numeric_limits<double>::infinity());
    return;
  }
  trilinear_values(sampler(), points, values);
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
  const std::vector<int>& nearest;  // tree-order triangle nearest each point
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

SceneSdf build_scene_sdf(const TriangleMesh& mesh, const SdfOptions& options,
                         const ProgressFn& progress) {
  const SdfGrid grid = sdf_grid_for(mesh, options);
  const TriangleBvh bvh(mesh.vertices, mesh.triangles);
  const BoundaryEdges edges(mesh.vertices, mesh.triangles);
  const int F = static_cast<int>(bvh.triangle_count());
  const double beta = options.winding_beta;

  const int bx = (grid.dims[0] + kBrick - 1) / kBrick, by = (grid.dims[1] + kBrick - 1) / kBrick,
            bz = (grid.dims[2] + kBrick - 1) / kBrick;
  const std::size_t bricks = static_cast<std::size_t>(bx) * by * bz;
  auto brick_block = [&](std::size_t brick) {
    const int ib = static_cast<int>(brick % bx);
    const int jb = static_cast<int>((brick / bx) % by);
    const int kb = static_cast<int>(brick / (static_cast<std::size_t>(bx) * by));
    Block b;
    b.lo = Eigen::Vector3i(ib, jb, kb) * kBrick;
    b.hi = (b.lo + Eigen::Vector3i::Constant(kBrick)).cwiseMin(grid.dims);
    return b;
  };
  // Progress from the calling thread only (the callback need not be thread-safe); the
  // distance pass is counted as the first half, the sign pass as the second.
  std::atomic<std::size_t> done{0};
  const std::thread::id caller = std::this_thread::get_id();
  auto tick = [&]() {
    const std::size_t n = ++done;
    if (progress && std::this_thread::get_id() == caller)
      progress(0.5 * static_cast<double>(n) / static_cast<double>(bricks), "sdf");
  };
  if (progress) progress(0.0, "sdf");

  // 1. Exact unsigned distance and nearest triangle at every point. Scanning a brick in
  // order, the previous point's nearest triangle gives a tight starting bound.
  std::vector<float> values(grid.point_count());
  std::vector<int> nearest(grid.point_count());
  parallel_for(bricks, [&](std::size_t b0, std::size_t b1) {
    for (std::size_t brick = b0; brick < b1; ++brick) {
      const Block b = brick_block(brick);
      int warm = -1;
      for (int k = b.lo[2]; k < b.hi[2]; ++k)
        for (int j = b.lo[1]; j < b.hi[1]; ++j)
          for (int i = b.lo[0]; i < b.hi[0]; ++i) {
            const Vec3 p = grid.point(i, j, k);
            double bound = std::numeric_limits<double>::infinity();
            if (warm >= 0)
              bound =
                  std::sqrt(closest_point_on_triangle(p, bvh.a(warm), bvh.b(warm), bvh.c(warm))) *
                      (1 + 1e-12) +
                  1e-300;
            TriangleBvh::ClosestHit hit = bvh.closest_point(p, bound);
            if (hit.tree_triangle < 0) hit = bvh.closest_point(p);
            warm = hit.tree_triangle;
            const std::size_t at = grid.index(i, j, k);
            values[at] = static_cast<float>(hit.distance);
            nearest[at] = hit.tree_triangle;
          }
      tick();
    }
  });

  // 2. Thresholds clamp(w at the centroid, 0, 1/2) of the triangles nearest to points whose
  // sign needs one, computed lazily by the sign pass.
  std::vector<std::atomic<double>> threshold(static_cast<std::size_t>(F));
  for (auto& t : threshold) t.store(-1.0, std::memory_order_relaxed);

  // 3. Signs, block by block.
  const SignContext context{grid, bvh, edges, nearest, threshold, beta, values};
  parallel_for(bricks, [&](std::size_t b0, std::size_t b1) {
    for (std::size_t brick = b0; brick < b1; ++brick) {
      sign_block(context, brick_block(brick));
      tick();
    }
  });
  if (progress) progress(1.0, "sdf");
  return SceneSdf(grid, std::move(values));
}

}  // namespace a3syn
