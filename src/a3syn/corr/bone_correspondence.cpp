#include "a3syn/corr/bone_correspondence.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <string>

#include "a3syn/core/errors.h"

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
      std::nth_element(d.begin(), d.begin() + d.size() / 2, d.end());
      sigma = d[d.size() / 2];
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
                                       const BoneCorrespondenceOptions& o) {
  if (matches.empty())
    throw InvalidInput("view has no matches (no visible vertex with a target pixel)");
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
  for (auto& [bone, list] : per_bone) {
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
