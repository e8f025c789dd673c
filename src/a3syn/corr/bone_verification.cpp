#include "a3syn/corr/bone_verification.h"

#include <algorithm>
#include <cmath>
#include <complex>
#include <cstdint>
#include <numeric>

#include "a3syn/core/errors.h"

namespace a3syn {
namespace {

using C = std::complex<double>;

C complex_of(const Vec2& p) { return {p.x(), p.y()}; }

Similarity2D similarity(C a, C origin, C shift) {
  Similarity2D m;
  m.a_re = a.real();
  m.a_im = a.imag();
  m.origin = Vec2(origin.real(), origin.imag());
  m.shift = Vec2(shift.real(), shift.imag());
  return m;
}

std::uint64_t splitmix(std::uint64_t& x) {
  std::uint64_t z = (x += 0x9e3779b97f4a7c15ULL);
  z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
  z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
  return z ^ (z >> 31);
}

std::vector<int> inliers_of(C a, C origin, C shift, const std::vector<C>& s,
                            const std::vector<C>& t, double r2) {
  std::vector<int> in;
  for (std::size_t i = 0; i < s.size(); ++i)
    if (std::norm(a * (s[i] - origin) + shift - t[i]) <= r2) in.push_back(static_cast<int>(i));
  return in;
}

//! Least-squares similarity of the listed pairs (centred: a = sum conj(ds) dt / sum |ds|^2).
void fit(const std::vector<int>& idx, const std::vector<C>& s, const std::vector<C>& t, C& a, C& ms,
         C& mt) {
  ms = mt = C{0, 0};
  for (int i : idx) {
    ms += s[static_cast<std::size_t>(i)];
    mt += t[static_cast<std::size_t>(i)];
  }
  ms /= static_cast<double>(idx.size());
  mt /= static_cast<double>(idx.size());
  C num{0, 0};
  double den = 0;
  for (int i : idx) {
    const C ds = s[static_cast<std::size_t>(i)] - ms, dt = t[static_cast<std::size_t>(i)] - mt;
    num += std::conj(ds) * dt;
    den += std::norm(ds);
  }
  a = den > 0 ? num / den : C{1, 0};
}

}  // namespace

SimilarityFit similarity_inliers(const std::vector<Vec2>& sources, const std::vector<Vec2>& targets,
                                 const BoneVerificationOptions& o, unsigned seed) {
  if (sources.size() != targets.size())
    throw InvalidInput("bone verification: " + std::to_string(sources.size()) + " sources for " +
                       std::to_string(targets.size()) + " targets");
  if (!(o.inlier_px >= 0) || o.iterations < 1 || !(o.max_scale >= 1) ||
      !(o.min_fraction >= 0 && o.min_fraction <= 1) || o.min_inliers < 2 || !(o.joint_px >= 0))
    throw InvalidInput(
        "bone verification: inlier and joint distances >= 0, iterations >= 1, max scale >= 1, "
        "minimum fraction in [0, 1] and at least 2 minimum inliers");
  SimilarityFit out;
  const std::size_t n = sources.size();
  if (n < static_cast<std::size_t>(o.min_inliers) || n < 2) return out;
  std::vector<C> s(n), t(n);
  for (std::size_t i = 0; i < n; ++i) {
    s[i] = complex_of(sources[i]);
    t[i] = complex_of(targets[i]);
  }
  const double r2 = o.inlier_px * o.inlier_px;
  // Source pairs closer than two pixels give no usable rotation and scale.
  constexpr double min_span2 = 4.0;
  std::uint64_t state = 0x5eedULL ^ (static_cast<std::uint64_t>(seed) << 32) ^ n;
  std::vector<int> best;
  for (int it = 0; it < o.iterations; ++it) {
    const std::size_t i = splitmix(state) % n;
    std::size_t j = splitmix(state) % (n - 1);
    if (j >= i) ++j;
    const C ds = s[j] - s[i];
    if (std::norm(ds) < min_span2) continue;
    const C a = (t[j] - t[i]) / ds;
    const double scale = std::abs(a);
    if (scale > o.max_scale || scale * o.max_scale < 1) continue;
    std::vector<int> in = inliers_of(a, s[i], t[i], s, t, r2);
    if (in.size() > best.size()) best.swap(in);
  }
  if (best.size() < 2) return out;
  // One least-squares refit on the inliers, kept when it holds at least as many.
  C a, ms, mt;
  fit(best, s, t, a, ms, mt);
  std::vector<int> again = inliers_of(a, ms, mt, s, t, r2);
  if (again.size() >= best.size()) {
    best.swap(again);
    fit(best, s, t, a, ms, mt);
  }
  if (best.size() < static_cast<std::size_t>(o.min_inliers) ||
      static_cast<double>(best.size()) < o.min_fraction * static_cast<double>(n))
    return out;
  out.found = true;
  out.inliers = std::move(best);
  out.map = similarity(a, ms, mt);
  return out;
}

std::vector<bool> joined_bones(const BoneJoints2D& k, const std::vector<const Similarity2D*>& maps,
                               const std::vector<int>& weight, double joint_px) {
  const std::size_t nb = maps.size();
  if (k.parent.size() != nb || k.joint.size() != nb || weight.size() != nb)
    throw InvalidInput("bone joint check: the skeleton has " + std::to_string(k.parent.size()) +
                       " bones, the maps " + std::to_string(nb));
  // Union-find over the bones with a map, joined where the joint agrees.
  std::vector<int> root(nb);
  std::iota(root.begin(), root.end(), 0);
  const auto find = [&](int b) {
    while (root[static_cast<std::size_t>(b)] != b) {
      const int up = root[static_cast<std::size_t>(b)];
      root[static_cast<std::size_t>(b)] = root[static_cast<std::size_t>(up)];
      b = up;
    }
    return b;
  };
  for (std::size_t b = 0; b < nb; ++b) {
    if (!maps[b]) continue;
    int a = k.parent[b];
    while (a >= 0 && !maps[static_cast<std::size_t>(a)]) a = k.parent[static_cast<std::size_t>(a)];
    if (a < 0) continue;
    const Vec2& j = k.joint[b];
    if (((*maps[b])(j) - (*maps[static_cast<std::size_t>(a)])(j)).norm() <= joint_px)
      root[static_cast<std::size_t>(find(static_cast<int>(b)))] = find(a);
  }
  std::vector<long> size(nb, 0);
  for (std::size_t b = 0; b < nb; ++b)
    if (maps[b]) size[static_cast<std::size_t>(find(static_cast<int>(b)))] += weight[b];
  const auto best = std::max_element(size.begin(), size.end()) - size.begin();
  std::vector<bool> keep(nb, false);
  for (std::size_t b = 0; b < nb; ++b)
    keep[b] = maps[b] && find(static_cast<int>(b)) == static_cast<int>(best);
  return keep;
}

}  // namespace a3syn
