#include "a3syn/rig/clip_sampling.h"

#include <algorithm>
#include <cmath>

#include "a3syn/core/errors.h"

namespace a3syn {

namespace {

void normalize_quat(double* q) {
  const double n = std::sqrt(q[0] * q[0] + q[1] * q[1] + q[2] * q[2] + q[3] * q[3]);
  if (n > 0)
    for (int i = 0; i < 4; ++i) q[i] /= n;
}

}  // namespace

std::vector<double> sample_sampler(const AnimationSampler& s, double t, bool is_rotation) {
  const int c = s.components;
  const std::size_t keys = s.input.size();
  // NaN compares false with every key and would index past the last one.
  if (!std::isfinite(t))
    throw InvalidInput("animation time " + std::to_string(t) + " is not finite");
  std::vector<double> out(c, 0.0);
  if (keys == 0 || c == 0) return out;
  const bool cubic = s.interpolation == Interpolation::CubicSpline;
  // Value of key k (skipping the in-tangent for CUBICSPLINE).
  auto value = [&](std::size_t k) { return s.output.data() + (cubic ? (3 * k + 1) : k) * c; };
  if (keys == 1 || t <= s.input.front()) {
    std::copy(value(0), value(0) + c, out.begin());
  } else if (t >= s.input.back()) {
    std::copy(value(keys - 1), value(keys - 1) + c, out.begin());
  } else {
    const std::size_t k1 = static_cast<std::size_t>(
        std::upper_bound(s.input.begin(), s.input.end(), t) - s.input.begin());
    const std::size_t k0 = k1 - 1;
    const double dt = s.input[k1] - s.input[k0];
    const double u = dt > 0 ? (t - s.input[k0]) / dt : 0.0;
    const double* a = value(k0);
    const double* b = value(k1);
    if (s.interpolation == Interpolation::Step) {
      std::copy(a, a + c, out.begin());
    } else if (cubic) {
      const double* out_tangent = s.output.data() + (3 * k0 + 2) * c;
      const double* in_tangent = s.output.data() + (3 * k1 + 0) * c;
      const double u2 = u * u, u3 = u2 * u;
      const double h00 = 2 * u3 - 3 * u2 + 1, h10 = u3 - 2 * u2 + u, h01 = -2 * u3 + 3 * u2,
                   h11 = u3 - u2;
      for (int i = 0; i < c; ++i)
        out[i] = h00 * a[i] + h10 * dt * out_tangent[i] + h01 * b[i] + h11 * dt * in_tangent[i];
    } else if (is_rotation && c == 4) {
      Quat qa(a[3], a[0], a[1], a[2]);
      Quat qb(b[3], b[0], b[1], b[2]);
      // Eigen's slerp takes the shorter arc.
      const Quat q = qa.normalized().slerp(u, qb.normalized());
      out = {q.x(), q.y(), q.z(), q.w()};
    } else {
      for (int i = 0; i < c; ++i) out[i] = a[i] + u * (b[i] - a[i]);
    }
  }
  if (is_rotation && c == 4) normalize_quat(out.data());
  return out;
}

RigState sample_clip(const RiggedAsset& asset, const Clip& clip, double t) {
  RigState state = rest_state(asset);
  for (const AnimationChannel& ch : clip.channels) {
    if (ch.node < 0 || ch.node >= static_cast<int>(asset.nodes.size())) continue;
    if (ch.sampler < 0 || ch.sampler >= static_cast<int>(clip.samplers.size())) continue;
    const bool rot = ch.path == ChannelPath::Rotation;
    const std::vector<double> v = sample_sampler(clip.samplers[ch.sampler], t, rot);
    LocalTransform& l = state.locals[ch.node];
    switch (ch.path) {
      case ChannelPath::Translation:
        if (v.size() >= 3) l.translation = Vec3(v[0], v[1], v[2]);
        break;
      case ChannelPath::Rotation:
        if (v.size() >= 4) l.rotation = Quat(v[3], v[0], v[1], v[2]);
        break;
      case ChannelPath::Scale:
        if (v.size() >= 3) l.scale = Vec3(v[0], v[1], v[2]);
        break;
      case ChannelPath::Weights:
        state.morph_weights[ch.node] = v;
        break;
    }
    // An animated node is TRS by definition (glTF forbids animating matrix nodes).
    if (ch.path != ChannelPath::Weights) l.use_matrix = false;
  }
  return state;
}

RigState sample_clip(const RiggedAsset& asset, const std::string& clip_name, double t) {
  const int c = asset.find_clip(clip_name);
  if (c < 0) {
    std::string names;
    for (const Clip& clip : asset.clips) names += (names.empty() ? "" : ", ") + clip.name;
    throw InvalidInput((asset.source.empty() ? std::string("asset") : asset.source.string()) +
                       ": no clip named '" + clip_name +
                       "' (clips: " + (names.empty() ? "none" : names) + ")");
  }
  return sample_clip(asset, asset.clips[c], t);
}

}  // namespace a3syn
