#include "a3syn/optim/losses.h"

#include <cmath>
#include <limits>

namespace a3syn {

namespace {

inline Vec3 vertex_of(const Articulation& m, const ChainState& st, int v) {
  return st.y.empty() ? posed_vertex(m, st, v) : st.y[v];
}

// Mean projection of a cluster.
inline Vec2 cluster_mean(const Articulation& m, const ChainState& st, const Camera& cam,
                         const BoneCluster& c) {
  Vec2 sum = Vec2::Zero();
  for (int v : c.vertices) sum += project_point(cam, vertex_of(m, st, v));
  return sum / static_cast<double>(c.vertices.size());
}

}  // namespace

double bc_loss(const Articulation& m, const ChainState& st, const FitView& view, double weight,
               std::vector<Mat34>* slot_bar) {
  if (view.clusters.empty()) return 0.0;
  const double nb = static_cast<double>(view.clusters.size());
  const Camera& cam = view.camera;
  double loss = 0.0;
  for (const BoneCluster& c : view.clusters) {
    const Vec2 r = cluster_mean(m, st, cam, c) - c.target;
    loss += r.squaredNorm();
    if (!slot_bar) continue;
    // d/du_v of weight * |mean - target|^2 / nb = weight * 2 r / (nb * n_b).
    const Vec2 g = (2.0 * weight / (nb * static_cast<double>(c.vertices.size()))) * r;
    for (int v : c.vertices) {
      const Vec3 y = vertex_of(m, st, v);
      const Vec3 p = cam.R * y + cam.t;
      const double iz = -1.0 / p.z();
      // J^T g with J = dp * R, dp the pinhole derivative in camera space.
      const Vec3 gp(cam.fx * iz * g.x(), -cam.fy * iz * g.y(),
                    (cam.fx * p.x() * g.x() - cam.fy * p.y() * g.y()) * iz * iz);
      lbs_vjp_vertex(m, v, cam.R.transpose() * gp, *slot_bar);
    }
  }
  return loss / nb;
}

std::vector<Vec2> bc_residuals(const Articulation& m, const ChainState& st, const FitView& view) {
  std::vector<Vec2> out;
  for (const BoneCluster& c : view.clusters)
    out.push_back(cluster_mean(m, st, view.camera, c) - c.target);
  return out;
}

double rp_loss(const Articulation& m, const FitParameters& p, double alpha, double weight,
               VecX* grad) {
  const int B = m.bone_count();
  if (B == 0) return 0.0;
  double loss = 0.0;
  for (int b = 0; b < B; ++b) {
    const double f = std::pow(alpha, m.bone_level()[b]);
    loss += f * p.A[b].squaredNorm();
    if (grad) grad->segment<3>(3 * b) += (2.0 * weight * f / B) * p.A[b];
  }
  return loss / B;
}

SdfLossValue sdf_loss_from_values(const Articulation& m, const SdfField& sdf,
                                  const SdfLossOptions& o, const std::vector<Vec3>& y,
                                  const std::vector<double>& psi, const std::vector<int>* ids,
                                  std::vector<Mat34>* slot_bar) {
  SdfLossValue out;
  const std::size_t n = psi.size();
  if (n == 0) return out;
  std::size_t argmin = 0;
  double penetration = 0.0;
  bool finite = true;
  for (std::size_t i = 0; i < n; ++i) {
    finite = finite && std::isfinite(psi[i]);
    if (psi[i] < psi[argmin]) argmin = i;
    if (psi[i] < 0.0) {
      penetration -= psi[i];
      ++out.penetrating;
    }
  }
  if (!finite) {
    out.value = out.weighted = std::numeric_limits<double>::quiet_NaN();
    return out;
  }
  auto vertex = [&](std::size_t i) { return ids ? (*ids)[i] : static_cast<int>(i); };
  out.pulling = psi[argmin] > 0.0;
  if (out.pulling) {
    out.value = psi[argmin];
    out.weighted = o.lambda_contact * out.value;
    if (slot_bar) {
      Vec3 g;
      sdf.value_and_gradient(y[argmin], g);
      lbs_vjp_vertex(m, vertex(argmin), o.lambda_contact * g, *slot_bar);
    }
    return out;
  }
  out.value = penetration;
  out.weighted = o.lambda_penetration * penetration;
  if (slot_bar)
    for (std::size_t i = 0; i < n; ++i) {
      if (!(psi[i] < 0.0)) continue;
      Vec3 g;
      sdf.value_and_gradient(y[i], g);
      lbs_vjp_vertex(m, vertex(i), -o.lambda_penetration * g, *slot_bar);
    }
  return out;
}

SdfLossValue sdf_loss(const Articulation& m, const ChainState& st, const SdfField& sdf,
                      const SdfLossOptions& o, std::vector<double>& psi,
                      std::vector<Mat34>* slot_bar) {
  if (st.y.empty()) return {};
  psi.resize(st.y.size());
  sdf.values(st.y, psi);
  return sdf_loss_from_values(m, sdf, o, st.y, psi, nullptr, slot_bar);
}

}  // namespace a3syn
