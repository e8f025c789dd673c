#pragma once
// The built-in example rig, made in code: a procedural quadruped of about 20 joints (spine,
// neck, head, four three-segment legs, tail) with smooth skin weights, simple colours and a
// few clips (walk, graze, sit, jump). Tests use it as a fixture; the demo poses it.
#include "a3syn/asset/asset.h"

namespace a3syn {

struct QuadrupedOptions {
  double body_length = 1.0;  //!< metres, nose to tail base
  int ring_segments = 12;    //!< tube resolution around each limb
};

RiggedAsset make_example_quadruped(const QuadrupedOptions& options = {});

//! A two-bone skinned cylinder along +Y: the smallest useful rig for tests.
RiggedAsset make_two_bone_cylinder(double length = 2.0, double radius = 0.2);

}  // namespace a3syn
