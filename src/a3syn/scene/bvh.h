#pragma once
// A bounding volume hierarchy over a triangle set: closest point, ray hits, triangles within
// a radius, and the fast generalised winding number (Barill et al. 2018, with the dipole
// and the first-moment (second-order) terms of the far-field expansion).
// Our own rather than Embree: the SDF's hot loop needs range queries and winding-number
// moments on the same tree, which Embree does not offer, and the scenes here are small
// (tens of thousands of triangles) so a plain binary tree builds in milliseconds.
#include <limits>
#include <vector>

#include <Eigen/Geometry>

#include "a3syn/core/math.h"

namespace a3syn {

class TriangleBvh {
 public:
  struct Node {
    Eigen::AlignedBox3d box;
    int first = 0;                    //!< leaf: first triangle (tree order); inner: left child
    int count = 0;                    //!< leaf: triangle count; inner: 0
    int right = -1;                   //!< inner: right child
    Vec3 center = Vec3::Zero();       //!< area-weighted centroid (winding-number expansion)
    Vec3 normal_area = Vec3::Zero();  //!< sum of area * unit normal of the triangles below
    double radius = 0;                //!< max distance from center to a vertex below
    //! First moment sum_t area_t * n_t * (centroid_t - center)^T, the second-order term.
    Mat3 moment = Mat3::Zero();
  };
  struct ClosestHit {
    double distance = std::numeric_limits<double>::infinity();
    Vec3 point = Vec3::Zero();
    int triangle = -1;       //!< input triangle index, -1 when nothing within max_distance
    int tree_triangle = -1;  //!< the same triangle in tree order (for a(), b(), c())
  };
  struct RayHit {
    double t = -1;      //!< distance along the (unit or not) direction, -1 for a miss
    int triangle = -1;  //!< input triangle index
  };

  TriangleBvh() = default;
  //! \param V #V vertices, \param F #F triangles (indices into V), \param leaf_size triangles per
  //! leaf
  TriangleBvh(const std::vector<Vec3>& V, const std::vector<Vec3i>& F, int leaf_size = 4);

  std::size_t triangle_count() const { return order_.size(); }
  const std::vector<Node>& nodes() const { return nodes_; }

  //! Nearest surface point to p (ties: any of them).
  ClosestHit closest_point(const Vec3& p,
                           double max_distance = std::numeric_limits<double>::infinity()) const;

  //! First hit of origin + t * dir with t in [t_min, t_max].
  RayHit intersect_ray(const Vec3& origin, const Vec3& dir, double t_min = 0.0,
                       double t_max = std::numeric_limits<double>::infinity()) const;

  //! Tree-order triangles whose distance to p is <= radius; appends to out.
  void triangles_within(const Vec3& p, double radius, std::vector<int>& out) const;

  //! Generalised winding number at p: sum of solid angles / 4pi (1 inside a closed outward
  //! mesh, 0 outside, jumps by 1 through any sheet from front to back). Nodes farther than
  //! beta * radius use their dipole; closer ones are summed exactly.
  double winding_number(const Vec3& p, double beta = 2.0) const;

  //! Triangle corners in tree order (index t in [0, triangle_count())).
  const Vec3& a(int t) const { return a_[static_cast<std::size_t>(t)]; }
  const Vec3& b(int t) const { return b_[static_cast<std::size_t>(t)]; }
  const Vec3& c(int t) const { return c_[static_cast<std::size_t>(t)]; }
  //! Input index of the tree-order triangle t.
  int input_index(int t) const { return order_[static_cast<std::size_t>(t)]; }

 private:
  int build(int first, int count, int leaf_size, std::vector<Vec3>& centroids, int depth);

  std::vector<Node> nodes_;
  std::vector<int> order_;
  std::vector<Vec3> a_, b_, c_;
  // Per tree-order triangle: centroid, area * normal, squared max corner distance from the
  // centroid (a far triangle's solid angle is its dipole, exact to second order).
  std::vector<Vec3> centroid_, area_normal_;
  std::vector<double> radius2_;
};

}  // namespace a3syn
