// The example quadruped's clips. Each frame is a body pose (hips position, a pitch added to
// every spine/neck/head/tail joint, a sideways wag for the tail) plus one target per leg; a
// two-bone planar IK turns leg targets into upper/lower angles, so planted feet stay exactly
// where they are put while the body moves. Keyframed clips ease between key poses; a leg whose
// neighbouring keys are both planted is re-solved every frame, otherwise its angles ease.
#include <algorithm>
#include <cmath>
#include <functional>
#include <numbers>

#include "a3syn/examples/example_quadruped_skeleton.h"

namespace a3syn::quadruped {

namespace {

constexpr double kFps = 30.0;
constexpr double kPi = std::numbers::pi;

//! Where a leg's ankle (the foot joint) goes and how its foot bone is pitched.
struct LegTarget {
  //! true: (y, z) is the ankle in world space and foot its world pitch (a planted or placed
  //! foot); false: (y, z) is an offset from the hip and foot an extra pitch, both in the
  //! body's frame (a tucked or reaching leg that moves with the body).
  bool world = true;
  double y = 0, z = 0, foot = 0;
};

struct BodyPose {
  Vec3 root = Vec3::Zero();       //!< hips offset from rest
  std::array<double, N> delta{};  //!< pitch added to each body joint's rest local pitch
  std::array<double, N> wag{};    //!< rotation about the joint's local z (sideways for the tail)
};

struct KeyPose {
  double t = 0;
  BodyPose body;
  std::array<LegTarget, 4> legs;
};

//! A solved frame: hips position and every joint's pitch and wag on top of the rest pose.
struct Frame {
  Vec3 root = Vec3::Zero();
  std::array<double, N> delta{};
  std::array<double, N> wag{};
};

double wrap(double a) { return std::remainder(a, 2 * kPi); }
double smooth(double u) { return u * u * (3 - 2 * u); }

//! World positions and pitches of every joint (the tail's wag is ignored: nothing depends on it).
void planar_fk(const Skeleton& s, const Frame& f, std::array<Vec3, N>& pos,
               std::array<double, N>& ang) {
  for (int j = 0; j < N; ++j) {
    const int p = s.parent[j];
    if (p < 0) {
      pos[j] = f.root;
      ang[j] = s.pitch[j] + f.delta[j];
    } else {
      pos[j] = pos[p] + rot_x(ang[p]) * s.local_offset[j];
      ang[j] = ang[p] + s.local_pitch[j] + f.delta[j];
    }
  }
}

LegTarget rest_target(const Skeleton& s, int leg, double dz = 0, double dy = 0) {
  const int foot = kLegUpper[leg] + 2;
  return {true, s.head[foot].y() + dy, s.head[foot].z() + dz, s.pitch[foot]};
}

LegTarget body_target(double y, double z, double foot) { return {false, y, z, foot}; }

//! Two-bone IK in the leg's y-z plane: hind knees bend forwards, front elbows backwards.
void solve_leg(const Skeleton& s, int leg, const LegTarget& target, Frame& f) {
  const int u = kLegUpper[leg], l = u + 1, ft = u + 2, p = s.parent[u];
  f.delta[u] = f.delta[l] = f.delta[ft] = 0;
  std::array<Vec3, N> pos;
  std::array<double, N> ang;
  planar_fk(s, f, pos, ang);
  const Vec2 hip(pos[u].y(), pos[u].z());
  const double body = ang[p] - s.pitch[p];
  Vec2 ankle;
  double foot;
  if (target.world) {
    ankle = Vec2(target.y, target.z);
    foot = target.foot;
  } else {
    const Vec3 off = rot_x(body) * Vec3(0, target.y, target.z);
    ankle = hip + Vec2(off.y(), off.z());
    foot = s.pitch[ft] + body + target.foot;
  }
  const double l1 = (s.head[l] - s.head[u]).norm(), l2 = (s.head[ft] - s.head[l]).norm();
  const Vec2 d = ankle - hip;
  const double dist = std::clamp(d.norm(), std::abs(l1 - l2) + 1e-9, (l1 + l2) * (1 - 1e-9));
  const double phi_d = std::atan2(d.y(), d.x());
  const double alpha =
      std::acos(std::clamp((l1 * l1 + dist * dist - l2 * l2) / (2 * l1 * dist), -1.0, 1.0));
  const bool hind = leg == kHindL || leg == kHindR;
  const double phi_u = hind ? phi_d - alpha : phi_d + alpha;
  const Vec2 knee = hip + l1 * Vec2(std::cos(phi_u), std::sin(phi_u));
  const double phi_l = std::atan2(ankle.y() - knee.y(), ankle.x() - knee.x());
  f.delta[u] = wrap(phi_u - ang[p] - s.local_pitch[u]);
  f.delta[l] = wrap(phi_l - phi_u - s.local_pitch[l]);
  f.delta[ft] = wrap(foot - phi_l - s.local_pitch[ft]);
}

Frame body_frame(const Skeleton& s, const BodyPose& b) {
  Frame f;
  f.root = s.head[kHips] + b.root;
  f.delta = b.delta;
  f.wag = b.wag;
  return f;
}

Frame resolve(const Skeleton& s, const BodyPose& b, const std::array<LegTarget, 4>& legs) {
  Frame f = body_frame(s, b);
  for (int leg = 0; leg < 4; ++leg) solve_leg(s, leg, legs[leg], f);
  return f;
}

BodyPose lerp(const BodyPose& a, const BodyPose& b, double u) {
  BodyPose o;
  o.root = (1 - u) * a.root + u * b.root;
  for (int j = 0; j < N; ++j) {
    o.delta[j] = (1 - u) * a.delta[j] + u * b.delta[j];
    o.wag[j] = (1 - u) * a.wag[j] + u * b.wag[j];
  }
  return o;
}

Frame keyed_frame(const Skeleton& s, const std::vector<KeyPose>& keys,
                  const std::vector<Frame>& solved, double t) {
  std::size_t k = 0;
  while (k + 2 < keys.size() && t > keys[k + 1].t) ++k;
  const double span = keys[k + 1].t - keys[k].t;
  const double u = smooth(std::clamp((t - keys[k].t) / span, 0.0, 1.0));
  Frame f = body_frame(s, lerp(keys[k].body, keys[k + 1].body, u));
  for (int leg = 0; leg < 4; ++leg) {
    const LegTarget& a = keys[k].legs[leg];
    const LegTarget& b = keys[k + 1].legs[leg];
    if (a.world && b.world) {
      solve_leg(
          s, leg,
          {true, (1 - u) * a.y + u * b.y, (1 - u) * a.z + u * b.z, (1 - u) * a.foot + u * b.foot},
          f);
    } else {
      for (int j = kLegUpper[leg]; j < kLegUpper[leg] + 3; ++j)
        f.delta[j] = (1 - u) * solved[k].delta[j] + u * solved[k + 1].delta[j];
    }
  }
  return f;
}

//! Frames at kFps (the last exactly at `duration`) into a clip: a rotation channel per joint
//! and the hips translation.
Clip to_clip(const std::string& name, const Skeleton& s, double duration, double scale, double dy,
             const std::function<Frame(double)>& frame_at) {
  Clip clip;
  clip.name = name;
  clip.duration = duration;
  const int frames = static_cast<int>(std::lround(duration * kFps));
  clip.samplers.resize(N + 1);
  for (int j = 0; j <= N; ++j) clip.samplers[j].components = j < N ? 4 : 3;
  std::array<Quat, N> previous;
  for (int i = 0; i <= frames; ++i) {
    const double t = i == frames ? duration : i / kFps;
    const Frame f = frame_at(t);
    for (int j = 0; j < N; ++j) {
      Quat q = Quat(rot_x(s.local_pitch[j] + f.delta[j])) *
               Quat(Eigen::AngleAxisd(f.wag[j], Vec3::UnitZ()));
      // Keep neighbouring keys in one hemisphere so any interpolation takes the short way.
      if (i > 0 && q.dot(previous[j]) < 0) q.coeffs() *= -1;
      previous[j] = q;
      AnimationSampler& smp = clip.samplers[j];
      smp.input.push_back(t);
      smp.output.insert(smp.output.end(), {q.x(), q.y(), q.z(), q.w()});
    }
    AnimationSampler& root = clip.samplers[N];
    root.input.push_back(t);
    const Vec3 r = scale * f.root + Vec3(0, dy, 0);
    root.output.insert(root.output.end(), {r.x(), r.y(), r.z()});
  }
  for (int j = 0; j < N; ++j) clip.channels.push_back({j, ChannelPath::Rotation, j});
  clip.channels.push_back({kHips, ChannelPath::Translation, N});
  return clip;
}

Clip keyed_clip(const std::string& name, const Skeleton& s, const std::vector<KeyPose>& keys,
                double scale, double dy) {
  std::vector<Frame> solved;
  solved.reserve(keys.size());
  for (const KeyPose& k : keys) solved.push_back(resolve(s, k.body, k.legs));
  return to_clip(name, s, keys.back().t, scale, dy,
                 [&](double t) { return keyed_frame(s, keys, solved, t); });
}

std::array<LegTarget, 4> planted(const Skeleton& s, double dz = 0) {
  return {rest_target(s, 0, dz), rest_target(s, 1, dz), rest_target(s, 2, dz),
          rest_target(s, 3, dz)};
}

//! A four-beat walk in place, one second a cycle: each foot is planted 70% of the cycle and
//! slides back under the body, then swings forward lifted; the hips bob twice a cycle.
Clip walk(const Skeleton& s, double scale, double dy) {
  const double period = 1.0, stance = 0.7, stride = 0.18, lift = 0.06;
  const std::array<double, 4> phase = {0.0, 0.5, 0.25, 0.75};  // hind L, hind R, front L, front R
  return to_clip("walk", s, period, scale, dy, [&](double t) {
    const double w = 2 * kPi * t / period;
    BodyPose b;
    b.root = Vec3(0, -0.015 + 0.008 * std::cos(2 * w), 0);
    b.delta[kHips] = 0.02 * std::sin(2 * w);
    b.delta[kNeck] = 0.05 * std::sin(2 * w + 1.0);
    b.delta[kHead] = -0.04 * std::sin(2 * w + 1.0);
    b.delta[kTail1] = -0.15;
    b.wag[kTail1] = 0.25 * std::sin(w);
    b.wag[kTail2] = 0.25 * std::sin(w - 0.8);
    b.wag[kTail3] = 0.30 * std::sin(w - 1.6);
    std::array<LegTarget, 4> legs;
    for (int leg = 0; leg < 4; ++leg) {
      const double p = std::fmod(t / period + phase[leg], 1.0);
      double dz, up = 0, curl = 0;
      if (p < stance) {
        dz = stride / 2 - stride * p / stance;
      } else {
        const double u = (p - stance) / (1 - stance);
        dz = -stride / 2 + stride * smooth(u);
        up = lift * std::sin(kPi * u);
        curl = 0.6 * std::sin(kPi * u);
      }
      legs[leg] = rest_target(s, leg, dz, up);
      legs[leg].foot += curl;
    }
    return resolve(s, b, legs);
  });
}

//! Lowers the head to the ground (neck and chest bend, body tips forward on planted feet), then
//! nibbles.
Clip graze(const Skeleton& s, double scale, double dy) {
  KeyPose rest{0.0, {}, planted(s)};
  KeyPose down = rest;
  down.t = 1.0;
  down.body.root = Vec3(0, -0.01, 0);
  down.body.delta[kHips] = 0.12;
  down.body.delta[kSpine1] = 0.03;
  down.body.delta[kSpine2] = 0.03;
  down.body.delta[kSpine3] = 0.15;
  down.body.delta[kNeck] = 1.45;
  down.body.delta[kHead] = -0.71;
  down.body.delta[kTail1] = -0.2;
  std::vector<KeyPose> keys = {rest, down};
  for (int i = 1; i <= 3; ++i) {
    KeyPose nibble = down;
    nibble.t = 1.0 + i / 3.0;
    nibble.body.delta[kHead] += (i % 2 == 1) ? -0.12 : 0.0;
    nibble.body.delta[kNeck] += (i % 2 == 1) ? 0.04 : 0.0;
    keys.push_back(nibble);
  }
  return keyed_clip("graze", s, keys, scale, dy);
}

//! Sits down over one second: rear lowered and tipped back, hind legs folded with the hocks on
//! the ground, front legs straight; then holds.
Clip sit(const Skeleton& s, double scale, double dy) {
  KeyPose rest{0.0, {}, planted(s)};
  KeyPose sat = rest;
  sat.t = 1.0;
  sat.body.root = Vec3(0, -0.245, 0.03);
  sat.body.delta[kHips] = -0.55;
  sat.body.delta[kNeck] = 0.30;
  sat.body.delta[kHead] = 0.20;
  sat.body.delta[kTail1] = 0.92;
  sat.body.delta[kTail2] = 0.1;
  sat.body.delta[kTail3] = 0.1;
  for (int leg : {kHindL, kHindR}) sat.legs[leg] = {true, 0.04, -0.31, kPi / 2};
  for (int leg : {kFrontL, kFrontR}) sat.legs[leg] = rest_target(s, leg, -0.02);
  KeyPose hold = sat;
  hold.t = 1.25;
  return keyed_clip("sit", s, {rest, sat, hold}, scale, dy);
}

//! Crouch, push off with the hind legs, tuck in flight, reach and land 0.6 ahead, stand.
Clip jump(const Skeleton& s, double scale, double dy) {
  const double ahead = 0.6;
  KeyPose rest{0.0, {}, planted(s)};
  KeyPose crouch = rest;
  crouch.t = 0.30;
  crouch.body.root = Vec3(0, -0.12, 0);
  crouch.body.delta[kNeck] = -0.1;
  crouch.body.delta[kHead] = 0.1;
  crouch.body.delta[kTail1] = -0.2;
  KeyPose push;
  push.t = 0.45;
  push.body.root = Vec3(0, 0.0, 0.06);
  push.body.delta[kHips] = -0.20;
  push.body.delta[kNeck] = -0.2;
  push.body.delta[kHead] = 0.15;
  push.body.delta[kTail1] = 0.3;
  push.legs = {rest_target(s, kHindL), rest_target(s, kHindR), body_target(-0.25, 0.12, 0.3),
               body_target(-0.25, 0.12, 0.3)};
  KeyPose apex;
  apex.t = 0.65;
  apex.body.root = Vec3(0, 0.30, 0.35);
  apex.body.delta[kNeck] = -0.1;
  apex.body.delta[kTail1] = 0.4;
  apex.legs = {body_target(-0.20, 0.10, -0.3), body_target(-0.20, 0.10, -0.3),
               body_target(-0.17, 0.04, 1.2), body_target(-0.17, 0.04, 1.2)};
  KeyPose reach;
  reach.t = 0.85;
  reach.body.root = Vec3(0, 0.06, 0.55);
  reach.body.delta[kHips] = 0.12;
  reach.body.delta[kNeck] = 0.1;
  reach.body.delta[kTail1] = 0.2;
  reach.legs = {body_target(-0.30, -0.02, 0.0), body_target(-0.30, -0.02, 0.0),
                body_target(-0.36, 0.12, 0.0), body_target(-0.36, 0.12, 0.0)};
  KeyPose land = rest;
  land.t = 1.0;
  land.body.root = Vec3(0, -0.08, ahead);
  land.body.delta[kNeck] = 0.1;
  land.legs = planted(s, ahead);
  KeyPose stand = rest;
  stand.t = 1.25;
  stand.body.root = Vec3(0, 0, ahead);
  stand.legs = planted(s, ahead);
  return keyed_clip("jump", s, {rest, crouch, push, apex, reach, land, stand}, scale, dy);
}

}  // namespace

std::vector<Clip> make_clips(const Skeleton& skeleton, double scale, double dy) {
  return {walk(skeleton, scale, dy), graze(skeleton, scale, dy), sit(skeleton, scale, dy),
          jump(skeleton, scale, dy)};
}

}  // namespace a3syn::quadruped
