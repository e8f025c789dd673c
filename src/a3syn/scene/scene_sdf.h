#pragma once
// The scene's signed distance field psi on a dense grid of cubic voxels.
//
// Magnitude: the exact Euclidean distance to the nearest triangle at every grid point.
// Sign (the rule, for open and non-manifold meshes as well as closed ones):
//   psi(p) < 0  iff  w(p) > clamp(w_bar(t*), 0, 1/2),
// where w is the generalised winding number of the whole triangle set (sum of signed solid
// angles / 4pi, Jacobson et al. 2013), t* the triangle nearest p, and w_bar(t) the winding
// number at t's centroid (its principal value: the mean of the values just in front of and
// just behind t). Consequences:
//   - closed, outward-oriented meshes (also several intersecting ones): w is 0 outside and
//     an integer >= 1 inside, the threshold is in (0, 1/2], so this is the usual "inside
//     iff w > 1/2";
//   - a lone plane: w_bar = 0 (a flat sheet sees itself edge-on), w > 0 behind it and < 0 in
//     front, so with the normal up it is negative below and positive above, also beyond
//     its edges (the sign follows the plane's extension there);
//   - an open box: inside, w exceeds the walls' w_bar, negative; far outside and above the
//     opening w is small, positive. The lower clamp at 0 keeps air in front of open
//     furniture (w < 0) outside even where the nearest face's w_bar is negative.
// w is evaluated with the fast winding number (second order, beta 2; errors up to about
// 0.02 on the scenes tested), so points whose exact w lies that close to their threshold
// (the rule's sign surfaces of open meshes, away from the geometry) may take either sign.
// For open meshes psi jumps where the sign flips away from the surface; trilinear values in
// cells across such a jump are not within a voxel of the exact field.
// Trilinear sampling with its analytic gradient; outside the grid the value is the border
// value at the clamped point plus the distance to the grid box (trilinear_grid.h).
// The grid is computed in bricks of 8^3 points, each from its own points only, so a grid can
// also be built lazily (SdfOptions::lazy): a brick is computed the first time a sample reads
// it, with the same values an eager build gives. The pipeline samples only near the object,
// which reaches a tenth of its cube or less.
#include <cstdint>
#include <memory>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "a3syn/asset/triangle_mesh.h"
#include "a3syn/core/progress.h"
#include "a3syn/scene/trilinear_grid.h"

namespace a3syn {

struct SdfOptions {
  //! Samples along the longest side of the grid box (used when voxel <= 0).
  int resolution = 128;
  //! Voxel edge length in scene units; > 0 overrides resolution.
  double voxel = 0.0;
  //! Grid box: the scene bounds grown by this many voxels on every side (reduced for tiny
  //! resolutions). Ignored when around is set.
  int padding_voxels = 2;
  //! Grid box = cube of half-size radius around this point instead of the scene bounds.
  std::optional<Vec3> around;
  double radius = 1.0;
  //! Winding-number far-field accuracy (Barill et al.'s beta): larger is slower and closer.
  double winding_beta = 2.0;
  //! Largest grid (values plus build work space) allowed, in bytes; 0 = half the machine's
  //! physical memory.
  std::uint64_t max_bytes = 0;
  //! Compute each brick on first use instead of all at once (same values; no progress).
  bool lazy = false;
};

//! Grid geometry: point (i, j, k) sits at origin + voxel * (i, j, k); x varies fastest.
struct SdfGrid {
  Vec3 origin = Vec3::Zero();
  double voxel = 1.0;
  Eigen::Vector3i dims = Eigen::Vector3i::Zero();

  std::size_t point_count() const {
    return static_cast<std::size_t>(dims[0]) * static_cast<std::size_t>(dims[1]) *
           static_cast<std::size_t>(dims[2]);
  }
  std::size_t index(int i, int j, int k) const {
    return (static_cast<std::size_t>(k) * static_cast<std::size_t>(dims[1]) +
            static_cast<std::size_t>(j)) *
               static_cast<std::size_t>(dims[0]) +
           static_cast<std::size_t>(i);
  }
  Vec3 point(int i, int j, int k) const { return origin + voxel * Vec3(i, j, k); }
  Vec3 max_corner() const {
    return origin + voxel * (dims - Eigen::Vector3i::Ones()).cast<double>();
  }
};

//! Grid a mesh gets under the options (no distances computed). InvalidInput for an empty or
//! non-finite mesh, resolution < 2, a non-positive voxel or radius, or a grid over
//! max_bytes (the message says how many bytes it would need).
SdfGrid sdf_grid_for(const TriangleMesh& mesh, const SdfOptions& options);

//! Bytes the build needs per grid point (values plus work space), for the memory check.
std::uint64_t sdf_bytes_per_point();

//! Safe to use from several threads at once, also while a lazy grid fills in; copies share
//! the values.
class SceneSdf {
 public:
  SceneSdf() = default;
  //! Takes a finished grid; values.size() must equal grid.point_count().
  SceneSdf(const SdfGrid& grid, std::vector<float> values);

  const SdfGrid& grid() const { return grid_; }
  //! Every value (a lazy grid computes its missing bricks first, in parallel).
  const std::vector<float>& values() const;
  float at(int i, int j, int k) const;

  //! psi at any point: trilinear inside the grid, border value + distance to the box outside.
  double sample(const Vec3& p) const;
  //! psi and its gradient (the exact gradient of the function sample() evaluates).
  double sample(const Vec3& p, Vec3& gradient) const;
  //! sample(p) at every point (values.size() == points.size()).
  void values(std::span<const Vec3> points, std::span<double> values) const;
  //! The whole grid as trilinear_grid.h samples it (computed completely first; valid while
  //! this SceneSdf lives).
  TrilinearGrid<float> sampler() const;
  //! An upper bound of trilinear_lipschitz(sampler()) that leaves a lazy grid as it is: that
  //! value itself once every brick is computed; otherwise exact over the computed bricks and,
  //! for the others, the largest jump a sign flip could make there (twice a bound of the
  //! distance plus a voxel), so mostly larger.
  double lipschitz_bound() const;

  //! Computes now, in parallel, the bricks of a lazy grid that samples at points of the ball
  //! (inside the grid box) read: for a caller that knows it will sample there.
  void compute_ball(const Vec3& centre, double radius) const;
  //! Bricks of 8^3 points in all, and how many are computed (all of them unless lazy).
  std::size_t brick_count() const;
  std::size_t computed_bricks() const;
  //! Seconds spent computing bricks so far, summed over threads (so that a caller timing
  //! other work can tell how much of it a lazy grid took).
  double brick_seconds() const;

 private:
  struct Store;
  SceneSdf(std::shared_ptr<Store> store, bool lazy);
  friend SceneSdf build_scene_sdf(const TriangleMesh&, const SdfOptions&, const ProgressFn&);
  bool complete() const;
  void set_view();

  SdfGrid grid_;
  std::shared_ptr<Store> store_;
  // What every sample asks, kept here to spare it a trip through store_.
  TrilinearGrid<float> view_;  //!< the values as trilinear_grid.h reads them; null if empty
  bool lazy_ = false;          //!< built lazily (maybe still incomplete)
};

//! Builds the SDF of a world-space triangle set (see the sign rule above). Degenerate
//! (zero-area) triangles are expected to be removed already (clean_scene_mesh); they do no
//! harm to distances but carry no winding number. Parallel over all cores; progress gets
//! fractions in [0, 1] with stage "sdf" from the calling thread. With options.lazy only the
//! grid is set up (a copy of the mesh's search trees; the mesh need not outlive the result).
SceneSdf build_scene_sdf(const TriangleMesh& mesh, const SdfOptions& options = {},
                         const ProgressFn& progress = {});

}  // namespace a3syn
