#pragma once
// The one interface to a signed distance field psi (positive outside, metres) and its gradient
// at points, as the fit's SDF loss reads it. The scene's SceneSdf plugs in through
// SceneSdfField (scene_sdf_field.h); tests use the analytic fields below, the speed bench the
// dense grid.
#include <functional>
#include <limits>
#include <span>
#include <vector>

#include "a3syn/core/math.h"
#include "a3syn/scene/trilinear_grid.h"

namespace a3syn {

class SdfField {
 public:
  virtual ~SdfField() = default;
  //! psi at every point (values.size() == points.size()).
  virtual void values(std::span<const Vec3> points, std::span<double> values) const = 0;
  //! psi at x and d psi / d x.
  virtual double value_and_gradient(const Vec3& x, Vec3& gradient) const = 0;
  //! An upper bound of |grad psi| everywhere (a Lipschitz constant), or +infinity when
  //! unknown. With a finite bound the fit skips vertices that provably neither penetrate nor
  //! come near the minimum, with the same loss and gradient.
  virtual double lipschitz() const { return std::numeric_limits<double>::infinity(); }
};

//! Any callable f(x, gradient*) -> psi (gradient may be null) as a field.
class FunctionSdf : public SdfField {
 public:
  using Fn = std::function<double(const Vec3&, Vec3*)>;
  explicit FunctionSdf(Fn f) : f_(std::move(f)) {}
  void values(std::span<const Vec3> points, std::span<double> values) const override;
  double value_and_gradient(const Vec3& x, Vec3& gradient) const override {
    return f_(x, &gradient);
  }

 private:
  Fn f_;
};

//! Half space: psi = n . x - offset (n normalised), e.g. a floor at height h: n = +Y, offset h.
class PlaneSdf : public SdfField {
 public:
  PlaneSdf(const Vec3& normal, double offset) : n_(normal.normalized()), d_(offset) {}
  void values(std::span<const Vec3> points, std::span<double> values) const override;
  double value_and_gradient(const Vec3& x, Vec3& gradient) const override {
    gradient = n_;
    return n_.dot(x) - d_;
  }
  double lipschitz() const override { return 1.0; }

 private:
  Vec3 n_;
  double d_;
};

//! Dense n^3 grid of samples over a box, sampled by trilinear_grid.h (trilinear inside, the
//! border value plus the distance to the box outside).
class GridSdf : public SdfField {
 public:
  //! Samples `field` at the n^3 grid nodes spanning [lo, hi]; InvalidInput for n < 2 or an
  //! empty box.
  GridSdf(const SdfField& field, const Vec3& lo, const Vec3& hi, int n);
  void values(std::span<const Vec3> points, std::span<double> values) const override;
  double value_and_gradient(const Vec3& x, Vec3& gradient) const override;
  //! From the largest sample difference along each axis, plus 1 for the part outside the box.
  double lipschitz() const override { return lipschitz_; }
  int resolution() const { return n_; }

 private:
  TrilinearGrid<double> grid() const;
  Vec3 lo_, hi_, inv_cell_;
  int n_;
  double lipschitz_ = 0.0;
  std::vector<double> v_;  //!< n^3, x fastest
};

}  // namespace a3syn
