#include "a3syn/scene/scene_sdf_field.h"

namespace a3syn {

SceneSdfField::SceneSdfField(const SceneSdf& sdf) : sdf_(sdf), lipschitz_(sdf.lipschitz_bound()) {}

void SceneSdfField::values(std::span<const Vec3> points, std::span<double> values) const {
  sdf_.values(points, values);
}

}  // namespace a3syn
