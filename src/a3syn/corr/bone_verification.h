#pragma once
// Geometric verification of bone matches (issue 13). Per bone: the pixels of a rigid bone move
// from our render to the proposal by nearly a 2D similarity (rotation, scale near 1 at the
// same camera, shift); gross mismatches scattered over other parts or the sky do not follow
// one such map, so RANSAC over the bone's matches keeps the consistent ones. Across bones: a
// bone's map and its parent's must carry their common joint to about the same pixel (the
// limb stays attached), so only the largest set of bones joined by such joints is kept; a bone
// matched whole onto another part (the mirror leg, the ground) breaks its joints and goes
// (docs/features.md).
#include <vector>

#include "a3syn/core/math.h"

namespace a3syn {

//! Off (inlier_px = 0) by default: the paper takes every match through the deviation filter.
struct BoneVerificationOptions {
  //! A match is an inlier when the similarity maps its source within this many pixels of its
  //! target; 0 = no verification.
  double inlier_px = 0;
  //! Hypotheses tried (pairs of matches, drawn deterministically).
  int iterations = 64;
  //! A hypothesis's scale must lie in [1 / max_scale, max_scale]: same camera, same object,
  //! so a bone neither shrinks to a point (matches collapsed onto a few cells) nor grows.
  double max_scale = 2.0;
  //! The bone is kept only when at least this fraction of its matches, and at least
  //! min_inliers of them, are inliers of the best map; otherwise all its matches go.
  double min_fraction = 0.3;
  int min_inliers = 3;
  //! Joint check (0 = off; needs the skeleton): a bone and its nearest verified ancestor are
  //! joined when their maps put the bone's joint within this many pixels of each other.
  double joint_px = 0;
};

//! t = a (s - origin) + shift, a = (a_re, a_im) as a complex number (rotation and scale).
struct Similarity2D {
  double a_re = 1, a_im = 0;
  Vec2 origin = Vec2::Zero(), shift = Vec2::Zero();
  Vec2 operator()(const Vec2& s) const {
    const Vec2 d = s - origin;
    return shift + Vec2(a_re * d.x() - a_im * d.y(), a_im * d.x() + a_re * d.y());
  }
};

struct SimilarityFit {
  bool found = false;        //!< enough inliers (min_inliers and min_fraction)
  std::vector<int> inliers;  //!< indices into the lists, increasing (empty unless found)
  Similarity2D map;          //!< least-squares similarity of the inliers
};

//! The best similarity from sources to targets and its inliers. Deterministic.
//! \param seed mixed into the draws (the bone's index), so bones draw different pairs
//! InvalidInput for lists of different lengths or options out of range.
SimilarityFit similarity_inliers(const std::vector<Vec2>& sources, const std::vector<Vec2>& targets,
                                 const BoneVerificationOptions& options, unsigned seed = 0);

//! The skeleton in the image the matches start from (our render).
struct BoneJoints2D {
  std::vector<int> parent;  //!< #B nearest ancestor that is a bone, -1 for none
  std::vector<Vec2> joint;  //!< #B the joint's pixel (where the bone meets its parent)
};

//! Of the bones with a map (maps[b] null: none), those of the largest set joined by joints
//! that agree (joint_px; the size of a set is its bones' inlier count); true per bone kept.
//! \param weight #B the bones' inlier counts
std::vector<bool> joined_bones(const BoneJoints2D& skeleton,
                               const std::vector<const Similarity2D*>& maps,
                               const std::vector<int>& weight, double joint_px);

}  // namespace a3syn
