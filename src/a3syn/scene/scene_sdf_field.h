#pragma once
// SceneSdf as an SdfField.
#include "a3syn/scene/scene_sdf.h"
#include "a3syn/scene/sdf_field.h"

namespace a3syn {

class SceneSdfField : public SdfField {
 public:
  //! Keeps a reference: sdf must outlive the field.
  explicit SceneSdfField(const SceneSdf& sdf);
  void values(std::span<const Vec3> points, std::span<double> values) const override;
  double value_and_gradient(const Vec3& x, Vec3& gradient) const override {
    return sdf_.sample(x, gradient);
  }
  //! Largest sample difference along each axis over the voxel, plus 1 outside the grid (see
  //! GridSdf); large across the sign jumps of open meshes, which only makes skipping rarer.
  double lipschitz() const override { return lipschitz_; }

 private:
  const SceneSdf& sdf_;
  double lipschitz_ = 0.0;
};

}  // namespace a3syn
