#include "a3syn/corr/kinematic_matching.h"

#include <cmath>
#include <cstdint>
#include <optional>
#include <string>

#include "a3syn/core/errors.h"
#include "a3syn/corr/bone_verification.h"

namespace a3syn {
namespace {

void check_bones(const PointBones& b, std::size_t points) {
  const int count = static_cast<int>(b.parent.size());
  if (b.bone.size() != points)
    throw InvalidInput("kinematic repair: " + std::to_string(b.bone.size()) + " point bones for " +
                       std::to_string(points) + " points");
  for (const int x : b.bone)
    if (x < -1 || x >= count)
      throw InvalidInput("kinematic repair: point bone " + std::to_string(x) + " of " +
                         std::to_string(count) + " bones");
  for (int k = 0; k < count; ++k) {
    int n = b.parent[static_cast<std::size_t>(k)], steps = 0;
    for (; n >= 0 && steps <= count; ++steps) {
      if (n >= count)
        throw InvalidInput("kinematic repair: bone " + std::to_string(k) + " has parent " +
                           std::to_string(n) + " of " + std::to_string(count) + " bones");
      n = b.parent[static_cast<std::size_t>(n)];
    }
    if (n < -1 || steps > count)
      throw InvalidInput("kinematic repair: the parents of bone " + std::to_string(k) +
                         " form a cycle or hold " + std::to_string(n));
  }
}

// The similarity that explains a bone's kept matches, if one does.
std::optional<Similarity2D> explain(const std::vector<int>& pts, const std::vector<Vec2>& points,
                                    const std::vector<FeatureMatch>& m,
                                    const BoneVerificationOptions& v, unsigned seed) {
  std::vector<Vec2> s, t;
  for (const int k : pts)
    if (m[static_cast<std::size_t>(k)].kept) {
      s.push_back(points[static_cast<std::size_t>(k)]);
      t.push_back(m[static_cast<std::size_t>(k)].pixel);
    }
  const SimilarityFit f = similarity_inliers(s, t, v, seed);
  if (!f.found) return std::nullopt;
  return f.map;
}

}  // namespace

KinematicRepair kinematic_repair(const FeatureMap& source, const std::vector<Vec2>& points,
                                 const PointBones& bones, const FeatureMap& target,
                                 const Image* region, const FeatureMatchOptions& options,
                                 const std::vector<FeatureMatch>& first) {
  if (!(options.kinematic_px > 0) || !std::isfinite(options.kinematic_px) ||
      !(options.kinematic_inlier_px > 0) || !std::isfinite(options.kinematic_inlier_px))
    throw InvalidInput("kinematic repair: the search radius and inlier distance must be > 0");
  if (first.size() != points.size())
    throw InvalidInput("kinematic repair: " + std::to_string(first.size()) + " matches for " +
                       std::to_string(points.size()) + " points");
  check_bones(bones, points.size());
  const std::size_t count = bones.parent.size();
  std::vector<std::vector<int>> of(count);
  for (std::size_t k = 0; k < points.size(); ++k)
    if (bones.bone[k] >= 0)
      of[static_cast<std::size_t>(bones.bone[k])].push_back(static_cast<int>(k));

  BoneVerificationOptions v;
  v.inlier_px = options.kinematic_inlier_px;
  KinematicRepair r{first};
  std::vector<std::optional<Similarity2D>> map(count);
  for (std::size_t b = 0; b < count; ++b)
    if (!of[b].empty()) {
      map[b] = explain(of[b], points, r.matches, v, static_cast<unsigned>(b));
      r.explained += map[b].has_value();
    }
  const auto anchor = [&](std::size_t b) {
    int a = bones.parent[b];
    while (a >= 0 && !map[static_cast<std::size_t>(a)])
      a = bones.parent[static_cast<std::size_t>(a)];
    return a;
  };
  FeatureMatchOptions near = options;
  near.search_px = options.kinematic_px;
  // Each pass repairs the unexplained bones whose nearest explained ancestor is nearer than
  // at their last repair; a bone explained by a pass carries its children in the next, so
  // there are at most as many passes as the tree is deep.
  std::vector<int> used(count, -1);
  std::vector<std::uint8_t> repaired(count, 0);
  for (std::size_t pass = 0; pass <= count; ++pass) {
    std::vector<int> redo;
    std::vector<Vec2> at, expected;
    std::vector<std::uint8_t> now(count, 0);
    for (std::size_t b = 0; b < count; ++b) {
      if (of[b].empty() || map[b]) continue;
      const int a = anchor(b);
      if (a < 0 || a == used[b]) continue;
      used[b] = a;
      now[b] = repaired[b] = 1;
      for (const int k : of[b]) {
        redo.push_back(k);
        at.push_back(points[static_cast<std::size_t>(k)]);
        expected.push_back((*map[static_cast<std::size_t>(a)])(at.back()));
      }
    }
    if (redo.empty()) break;
    const std::vector<FeatureMatch> again =
        match_features(source, at, target, region, near, &expected);
    for (std::size_t k = 0; k < redo.size(); ++k)
      r.matches[static_cast<std::size_t>(redo[k])] = again[k];
    for (std::size_t b = 0; b < count; ++b)
      if (now[b]) map[b] = explain(of[b], points, r.matches, v, static_cast<unsigned>(b));
  }
  // A repair that no similarity explains is no better evidence than the first match (a
  // search confined to a disc finds something in it whatever the features say): those bones
  // keep their first matches, so the bone filter judges them as without the repair.
  for (std::size_t b = 0; b < count; ++b) {
    r.repaired += repaired[b];
    r.recovered += repaired[b] && map[b];
    if (repaired[b] && !map[b])
      for (const int k : of[b])
        r.matches[static_cast<std::size_t>(k)] = first[static_cast<std::size_t>(k)];
  }
  return r;
}

}  // namespace a3syn
