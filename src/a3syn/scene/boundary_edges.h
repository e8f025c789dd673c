#pragma once
// The boundary of a triangle set as the winding number sees it: edges whose oriented uses
// do not cancel once corners are matched by exact position. A closed (possibly
// self-intersecting) mesh has none, and then its winding number is an integer constant off
// the surface; otherwise |grad w(x)| <= sum_e m_e len_e / (4 pi dist(x, e)^2) (the
// Biot-Savart field of the boundary), which bounds how far w can drift over a region that
// the surface does not cross.
#include <limits>
#include <vector>

#include <Eigen/Geometry>

#include "a3syn/core/math.h"

namespace a3syn {

class BoundaryEdges {
 public:
  BoundaryEdges() = default;
  //! \param V #V vertices, \param F #F triangles
  BoundaryEdges(const std::vector<Vec3>& V, const std::vector<Vec3i>& F);

  std::size_t size() const { return p0_.size(); }

  //! Upper bound on |grad w| over the box (valid where the surface does not pass): 0 without
  //! boundary edges, +inf when an edge's box touches the box or the bound exceeds cap.
  double gradient_bound(const Eigen::AlignedBox3d& box,
                        double cap = std::numeric_limits<double>::infinity()) const;

 private:
  struct Node {
    Eigen::AlignedBox3d box;
    double length = 0;                     //!< sum of multiplicity * length below
    int first = 0, count = 0, right = -1;  //!< leaf: edge range; inner: left = first
  };
  int build(int first, int count);

  std::vector<Vec3> p0_, p1_;
  std::vector<double> weight_;  //!< multiplicity * length
  std::vector<Node> nodes_;
};

}  // namespace a3syn
