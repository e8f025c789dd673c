#include "a3syn/bench/pose_error.h"

#include "a3syn/core/errors.h"

namespace a3syn {

std::vector<int> weighted_bones(const Articulation& m) {
  std::vector<bool> w(m.bone_count(), false);
  const auto& in = m.influences();
  for (std::size_t k = 0; k < in.slot.size(); ++k) {
    const int b = m.node_bone()[m.slot_node()[in.slot[k]]];
    if (b >= 0 && in.q[k][3] > 0.0) w[b] = true;
  }
  std::vector<int> out;
  for (int b = 0; b < m.bone_count(); ++b)
    if (w[b]) out.push_back(b);
  return out;
}

double mean_joint_error(const std::vector<Vec3>& a, const std::vector<Vec3>& b,
                        const std::vector<int>& bones) {
  double s = 0.0;
  for (int i : bones) s += (a[i] - b[i]).norm();
  return bones.empty() ? 0.0 : s / static_cast<double>(bones.size());
}

double mean_point_error(const std::vector<Vec3>& a, const std::vector<Vec3>& b) {
  if (a.size() != b.size())
    throw InvalidInput("mean_point_error: " + std::to_string(a.size()) + " against " +
                       std::to_string(b.size()) + " points");
  double s = 0.0;
  for (std::size_t i = 0; i < a.size(); ++i) s += (a[i] - b[i]).norm();
  return a.empty() ? 0.0 : s / static_cast<double>(a.size());
}

}  // namespace a3syn
