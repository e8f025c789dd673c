#include "a3syn/optim/losses.h"

#include <algorithm>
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
               std::vector<Mat34>* slot_bar, BcWorkspace* workspace) {
  const std::size_t nc = view.clusters.size();
  if (nc == 0) return 0.0;
  BcWorkspace local;
  BcWorkspace& ws = workspace ? *workspace : local;
  const Camera& cam = view.camera;
  const bool posed = !st.y.empty();
  const Mat3 R = cam.R;
  const Vec3 t = cam.t;
  double loss = 0.0;
  // The adjoint is gathered in camera space and turned to world once per slot.
  if (slot_bar) ws.slot_bar_camera.assign(st.slot.size(), Mat34::Zero());
  const SkinInfluences& in = m.influences();
  const int* slot = in.slot.data();
  const Vec4* q = in.q.data();
  const int* ib = in.begin.data();
  for (const BoneCluster& cl : view.clusters) {
    const std::size_t n = cl.vertices.size();
    ws.projected.resize(std::max(ws.projected.size(), n));
    double sa = 0.0, sb = 0.0;
    for (std::size_t e = 0; e < n; ++e) {
      const int v = cl.vertices[e];
      const Vec3 y = posed ? st.y[v] : lbs_vertex(in, st.slot.data(), v);
      const Vec3 p = R * y + t;
      const double iz = -1.0 / p.z();
      const double a = p.x() * iz, bb = p.y() * iz;
      ws.projected[e] = Vec3(a, bb, iz);
      sa += a;
      sb += bb;
    }
    const double inv_n = 1.0 / static_cast<double>(n);
    // The mean of the normalised coordinates maps to the pixel of the mean projection.
    const Vec2 r = image_point(cam, sa * inv_n, sb * inv_n) - cl.target;
    loss += r.squaredNorm();
    if (!slot_bar) continue;
    // d/du_v of weight |mean - target|^2 / nc is g = 2 weight r / (nc n_b); in camera space
    // the pinhole adjoint is iz (fx g0, -fy g1, fx a g0 - fy b g1).
    const double s = 2.0 * weight * inv_n / static_cast<double>(nc);
    const double G0 = cam.fx * s * r.x(), G1 = cam.fy * s * r.y();
    for (std::size_t e = 0; e < n; ++e) {
      const Vec3& pr = ws.projected[e];
      const Vec3 gp = pr.z() * Vec3(G0, -G1, G0 * pr.x() - G1 * pr.y());
      const int v = cl.vertices[e];
      for (int k = ib[v]; k < ib[v + 1]; ++k) {
        double* M = ws.slot_bar_camera[slot[k]].data();  // column-major 3x4 += gp q^T
        const double* qk = q[k].data();
        for (int c = 0; c < 4; ++c) {
          M[3 * c] += gp.x() * qk[c];
          M[3 * c + 1] += gp.y() * qk[c];
          M[3 * c + 2] += gp.z() * qk[c];
        }
      }
    }
  }
  if (slot_bar)
    for (std::size_t sidx = 0; sidx < ws.slot_bar_camera.size(); ++sidx)
      (*slot_bar)[sidx].noalias() += R.transpose() * ws.slot_bar_camera[sidx];
  return loss / static_cast<double>(nc);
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

double tp_loss(const Articulation& m, const FitParameters& p, double weight, VecX* grad) {
  const int M = m.translated_count();
  if (M == 0) return 0.0;
  const int base = 3 * m.bone_count() + 7;
  double loss = 0.0;
  for (int k = 0; k < M; ++k) {
    loss += p.D[k].squaredNorm();
    if (grad) grad->segment<3>(base + 3 * k) += (2.0 * weight / M) * p.D[k];
  }
  return loss / M;
}

SeamValue seam_loss(const Articulation& m, const ChainState& st, double weight,
                    std::vector<Mat34>* world_bar) {
  SeamValue out;
  const double inv_l2 = 1.0 / (m.body_length() * m.body_length());
  for (const Articulation::Seam& s : m.seams()) {
    const Vec3 g = st.world[s.node_a] * s.e_a - st.world[s.node_b] * s.e_b - s.rest_offset;
    out.value += s.weight * g.squaredNorm() * inv_l2;
    out.max_gap = std::max(out.max_gap, g.norm() / m.body_length());
    if (!world_bar) continue;
    const Vec3 gb = (2.0 * weight * s.weight * inv_l2) * g;
    (*world_bar)[s.node_a].noalias() += gb * s.e_a.transpose();
    (*world_bar)[s.node_b].noalias() -= gb * s.e_b.transpose();
  }
  return out;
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
