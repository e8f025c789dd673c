#pragma once
// Internal to the example quadruped: its planar skeleton (every bone lies in a y-z plane, so a
// joint's rest rotation is a pitch about +x), shared by the mesh builder and the clip maker.
#include <array>
#include <string>
#include <vector>

#include "a3syn/asset/asset.h"

namespace a3syn::quadruped {

enum Joint {
  kHips,
  kSpine1,
  kSpine2,
  kSpine3,
  kNeck,
  kHead,
  kTail1,
  kTail2,
  kTail3,
  kHindUpperL,
  kHindLowerL,
  kHindFootL,
  kHindUpperR,
  kHindLowerR,
  kHindFootR,
  kFrontUpperL,
  kFrontLowerL,
  kFrontFootL,
  kFrontUpperR,
  kFrontLowerR,
  kFrontFootR,
  kJointCount
};
constexpr int N = kJointCount;

//! The four legs, each three joints (upper, lower, foot) in index order.
enum Leg { kHindL, kHindR, kFrontL, kFrontR };
constexpr std::array<int, 4> kLegUpper = {kHindUpperL, kHindUpperR, kFrontUpperL, kFrontUpperR};

//! Rest skeleton in world space. A joint's bone runs from head to tail; its world rest rotation
//! is R_x(pitch) with R_x(pitch) * +y = bone direction. Parents have smaller indices.
struct Skeleton {
  std::array<std::string, N> name;
  std::array<int, N> parent;
  std::array<Vec3, N> head;
  std::array<Vec3, N> tail;
  std::array<double, N> pitch;        //!< world rest pitch
  std::array<double, N> local_pitch;  //!< pitch - parent pitch
  std::array<Vec3, N> local_offset;   //!< R_x(-parent pitch) * (head - parent head); root: head
};

//! The skeleton of the unscaled design (about 1 unit nose to tail base), feet near y = 0.
Skeleton design_skeleton();

//! Same skeleton under x -> s * x + (0, dy, 0) (pitches are unchanged).
Skeleton transformed(const Skeleton& s, double scale, double dy);

//! Rotation about +x by angle a.
Mat3 rot_x(double a);

//! The clips walk, graze, sit, jump, in the skeleton's space (node i = joint i; hips carries
//! the root translation).
std::vector<Clip> make_clips(const Skeleton& skeleton, double scale, double dy);

}  // namespace a3syn::quadruped
