#include "a3syn/corr/bone_correspondence.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <string>

#include "a3syn/core/errors.h"
#include "a3syn/core/median.h"

namespace a3syn {

namespace {

//! Per-axis median of the matches' pixels (mean of the middle two for an even count, so two
//! matches are centred between them like the mean).
Vec2 median_pixel(const std::vector<const VertexMatch*>& list) {
  std::vector<double> x, y;
  x.reserve(list.size());
  y.reserve(list.size());
  for (const VertexMatch* m : list) {
    x.push_back(m->pixel.x());
    y.push_back(m->pixel.y());
  }
  const std::size_t k = list.size() / 2;
  auto median = [k](std::vector<double>& a) {
    std::nth_element(a.begin(), a.begin() + k, a.end());
    if (a.size() % 2 == 1) return a[k];
    return 0.5 * (a[k] + *std::max_element(a.begin(), a.begin() + k));
  };
  return Vec2(median(x), median(y));
}

//! The bone's best similarity from source to matched pixels (verify; its outliers counted in
//! out); the inliers are left in list (none when the bone has no map).
SimilarityFit verify_bone(int bone, std::vector<const VertexMatch*>& list,
                          const std::vector<Vec2>& source_pixels, const BoneVerificationOptions& o,
                          BoneCorrespondence& out) {
  std::vector<Vec2> s, t;
  for (const VertexMatch* m : list) {
    s.push_back(source_pixels[static_cast<std::size_t>(m->vertex)]);
    t.push_back(m->pixel);
  }
  SimilarityFit f = similarity_inliers(s, t, o, static_cast<unsigned>(bone));
  std::vector<const VertexMatch*> keep;
  for (int i : f.inliers) keep.push_back(list[static_cast<std::size_t>(i)]);
  out.dropped_geometry += static_cast<int>(list.size() - keep.size());
  list.swap(keep);
  return f;
}

//! Per bone, verify (when on) and keep the bones of the largest joined set (joint check).
void verify_bones(std::map<int, std::vector<const VertexMatch*>>& per_bone, int bone_count,
                  const BoneVerificationOptions& o, const MatchSource& src,
                  BoneCorrespondence& out) {
  std::vector<SimilarityFit> fits(static_cast<std::size_t>(bone_count));
  for (auto& [bone, list] : per_bone)
    fits[static_cast<std::size_t>(bone)] = verify_bone(bone, list, *src.pixels, o, out);
  if (!(o.joint_px > 0)) return;
  std::vector<const Similarity2D*> maps(static_cast<std::size_t>(bone_count), nullptr);
  std::vector<int> weight(static_cast<std::size_t>(bone_count), 0);
  for (std::size_t b = 0; b < fits.size(); ++b)
    if (fits[b].found) {
      maps[b] = &fits[b].map;
      weight[b] = static_cast<int>(fits[b].inliers.size());
    }
  const std::vector<bool> keep = joined_bones(*src.skeleton, maps, weight, o.joint_px);
  for (auto& [bone, list] : per_bone)
    if (!keep[static_cast<std::size_t>(bone)]) {
      out.dropped_joints += static_cast<int>(list.size());
      list.clear();
    }
}

//! One bone's matches through the deviation filter (counting what it drops in out); the
//! cluster's target is the sum of the survivors' pixels (the caller divides).
BoneCluster filter_bone(int bone, const std::vector<const VertexMatch*>& list,
                        const BoneCorrespondenceOptions& o, BoneCorrespondence& out) {
  std::vector<const VertexMatch*> keep = list;
  for (int pass = 0; pass < std::max(o.filter_passes, 1) && !keep.empty(); ++pass) {
    Vec2 centre = Vec2::Zero();
    if (o.center == FilterCenter::median) {
      centre = median_pixel(keep);
    } else {
      for (const VertexMatch* m : keep) centre += m->pixel;
      centre /= static_cast<double>(keep.size());
    }
    double sigma = 0.0;
    if (o.scale == FilterScale::median) {
      std::vector<double> d;
      d.reserve(keep.size());
      for (const VertexMatch* m : keep) d.push_back((m->pixel - centre).norm());
      sigma = upper_median(std::move(d));
    } else {
      double var = 0.0;
      for (const VertexMatch* m : keep) var += (m->pixel - centre).squaredNorm();
      // Standard deviation of the 2D points: root mean squared distance to the centre.
      sigma = std::sqrt(var / static_cast<double>(keep.size()));
    }
    std::vector<const VertexMatch*> next;
    for (const VertexMatch* m : keep) {
      if ((m->pixel - centre).norm() > o.std_factor * sigma) {
        ++out.dropped_outlier;
        continue;
      }
      next.push_back(m);
    }
    keep.swap(next);
  }
  BoneCluster c;
  c.bone = bone;
  for (const VertexMatch* m : keep) {
    c.vertices.push_back(m->vertex);
    c.target += m->pixel;
  }
  return c;
}

}  // namespace

BoneCorrespondence bone_correspondence(const std::vector<int>& vertex_bone, int bone_count,
                                       const std::vector<VertexMatch>& matches,
                                       const BoneCorrespondenceOptions& o,
                                       const MatchSource& source) {
  if (matches.empty())
    throw InvalidInput("view has no matches (no visible vertex with a target pixel)");
  if (o.verify.inlier_px > 0 && (!source.pixels || source.pixels->size() != vertex_bone.size()))
    throw InvalidInput(
        "bone verification needs every vertex's source pixel (our render's projections)");
  if (o.verify.inlier_px > 0 && o.verify.joint_px > 0 && !source.skeleton)
    throw InvalidInput("the bone joint check needs the skeleton's joints in our render");
  BoneCorrespondence out;
  out.matches = static_cast<int>(matches.size());
  const int nv = static_cast<int>(vertex_bone.size());
  std::vector<char> seen(nv, 0);
  std::map<int, std::vector<const VertexMatch*>> per_bone;
  for (std::size_t i = 0; i < matches.size(); ++i) {
    const VertexMatch& m = matches[i];
    const std::string where = "match " + std::to_string(i);
    if (m.vertex < 0 || m.vertex >= nv)
      throw InvalidInput(where + ": vertex " + std::to_string(m.vertex) +
                         " out of range (the object has " + std::to_string(nv) + " vertices)");
    if (seen[m.vertex])
      throw InvalidInput(where + ": vertex " + std::to_string(m.vertex) + " is listed twice");
    seen[m.vertex] = 1;
    if (!std::isfinite(m.pixel.x()) || !std::isfinite(m.pixel.y()))
      throw InvalidInput(where + " (vertex " + std::to_string(m.vertex) +
                         "): pixel is not a finite number");
    if (!std::isfinite(m.score))
      throw InvalidInput(where + " (vertex " + std::to_string(m.vertex) +
                         "): score is not a finite number");
    if (m.bone >= bone_count)
      throw InvalidInput(where + ": bone " + std::to_string(m.bone) +
                         " does not exist (the rig has " + std::to_string(bone_count) + " bones)");
    const int b = m.bone >= 0 ? m.bone : vertex_bone[m.vertex];
    if (b < 0) {
      ++out.unassigned;
      continue;
    }
    if (m.score < o.tau) {
      ++out.dropped_score;
      continue;
    }
    per_bone[b].push_back(&m);
  }
  if (o.verify.inlier_px > 0) verify_bones(per_bone, bone_count, o.verify, source, out);
  for (auto& [bone, list] : per_bone) {
    if (list.empty()) continue;
    BoneCluster c = filter_bone(bone, list, o, out);
    if (static_cast<int>(c.vertices.size()) < std::max(o.min_vertices, 1)) {
      out.dropped_small += static_cast<int>(c.vertices.size());
      continue;
    }
    c.target /= static_cast<double>(c.vertices.size());
    out.clusters.push_back(std::move(c));
  }
  return out;
}

BoneCorrespondenceOptions robust_correspondence_options() {
  BoneCorrespondenceOptions o;
  o.center = FilterCenter::median;
  o.filter_passes = 2;
  o.min_vertices = 2;
  return o;
}

}  // namespace a3syn
