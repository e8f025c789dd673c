#include "a3syn/corr/feature_matching.h"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <limits>
#include <map>

#include "a3syn/core/errors.h"
#include "a3syn/core/parallel.h"

namespace a3syn {
namespace {

using MatF = Eigen::Matrix<float, Eigen::Dynamic, Eigen::Dynamic>;

float dot(const float* a, const float* b, int n) {
  float s = 0;
  for (int k = 0; k < n; ++k) s += a[k] * b[k];
  return s;
}

std::vector<std::uint8_t> allowed_cells(const FeatureMap& t, const Image* region) {
  std::vector<std::uint8_t> ok(t.cell_count(), 1);
  if (!region) return ok;
  for (int j = 0; j < t.height; ++j)
    for (int i = 0; i < t.width; ++i) {
      const Vec2 c = cell_center(t, i, j);
      const int x = std::clamp(static_cast<int>(c.x()), 0, region->width - 1);
      const int y = std::clamp(static_cast<int>(c.y()), 0, region->height - 1);
      ok[static_cast<std::size_t>(j) * t.width + i] = region->at(x, y) >= 128;
    }
  return ok;
}

// Source cells, each once however many points fall in it, and each point's cell.
struct SourceCells {
  std::vector<std::pair<int, int>> cells;
  std::vector<int> cell_of_point;
};

SourceCells source_cells(const FeatureMap& source, const std::vector<Vec2>& points) {
  SourceCells sc;
  std::map<std::pair<int, int>, int> index;
  sc.cell_of_point.resize(points.size());
  for (std::size_t p = 0; p < points.size(); ++p) {
    int i = 0, j = 0;
    cell_of(source, points[p], i, j);
    const auto [it, fresh] = index.try_emplace({i, j}, static_cast<int>(sc.cells.size()));
    if (fresh) sc.cells.push_back({i, j});
    sc.cell_of_point[p] = it->second;
  }
  return sc;
}

// Each source column's best target column (and cosine), and each target's best source.
struct BestCosines {
  std::vector<int> best_t;
  std::vector<float> best_ts;
  std::vector<float> second_ts;  //!< best cosine beyond the ratio radius (with the ratio test)
  std::vector<int> best_s;
  std::vector<float> best_ss;
};

// Cosines block by block, so the ns x nt matrix is never held whole.
//! \param centres the target cells' centres when the ratio test's second best is wanted
BestCosines best_cosines(const MatF& S, const MatF& T, const std::vector<Vec2>* centres,
                         double radius) {
  const int ns = static_cast<int>(S.cols()), nt = static_cast<int>(T.cols());
  constexpr float lowest = -std::numeric_limits<float>::infinity();
  BestCosines b{std::vector<int>(ns, -1), std::vector<float>(ns, lowest),
                std::vector<float>(centres ? ns : 0, lowest), std::vector<int>(nt, -1),
                std::vector<float>(nt, lowest)};
  const double r2 = radius * radius;
  constexpr int block = 64;
  for (int s0 = 0; s0 < ns; s0 += block) {
    const int n = std::min(block, ns - s0);
    const MatF C = S.middleCols(s0, n).transpose() * T;  // n x nt
    for (int r = 0; r < n; ++r) {
      Eigen::Index c = 0;
      b.best_ts[s0 + r] = C.row(r).maxCoeff(&c);
      b.best_t[s0 + r] = static_cast<int>(c);
      if (!centres) continue;
      const Vec2 at = (*centres)[static_cast<std::size_t>(c)];
      float second = lowest;
      for (int t = 0; t < nt; ++t)
        if (C(r, t) > second && ((*centres)[static_cast<std::size_t>(t)] - at).squaredNorm() > r2)
          second = C(r, t);
      b.second_ts[s0 + r] = second;
    }
    for (int t = 0; t < nt; ++t) {
      Eigen::Index r = 0;
      const float v = C.col(t).maxCoeff(&r);
      if (v > b.best_ss[t]) {
        b.best_ss[t] = v;
        b.best_s[t] = s0 + static_cast<int>(r);
      }
    }
  }
  return b;
}

// Sub-cell position of the match of descriptor q whose best cell is (ti, tj) with cosine
// best: the softmax-weighted centre of the allowed cells in the window around it.
Vec2 refine_match(const FeatureMap& target, const std::vector<std::uint8_t>& ok, const float* q,
                  int ti, int tj, float best, const FeatureMatchOptions& o) {
  Vec2 sum = Vec2::Zero();
  double wsum = 0;
  for (int j = std::max(tj - o.window, 0); j <= std::min(tj + o.window, target.height - 1); ++j)
    for (int i = std::max(ti - o.window, 0); i <= std::min(ti + o.window, target.width - 1); ++i) {
      if (!ok[static_cast<std::size_t>(j) * target.width + i]) continue;
      const double w = std::exp((dot(q, target.at(i, j), target.dim) - best) / o.temperature);
      sum += w * cell_center(target, i, j);
      wsum += w;
    }
  return sum / wsum;  // the best cell itself is in the window with weight 1
}

}  // namespace

std::vector<FeatureMatch> match_features(const FeatureMap& source, const std::vector<Vec2>& points,
                                         const FeatureMap& target, const Image* region,
                                         const FeatureMatchOptions& o) {
  if (source.dim != target.dim || source.dim <= 0)
    throw InvalidInput("feature matching: descriptor lengths differ (" +
                       std::to_string(source.dim) + " and " + std::to_string(target.dim) + ")");
  if (region && (region->channels != 1 || region->empty()))
    throw InvalidInput("feature matching: the region must be a one-channel mask");
  if (o.window < 0 || !(o.temperature > 0) || !(o.mutual_radius >= 0) || !(o.ratio >= 0) ||
      !(o.ratio_radius >= 0))
    throw InvalidInput(
        "feature matching: window >= 0, temperature > 0, mutual radius, ratio and ratio radius "
        ">= 0");
  const int D = source.dim;
  std::vector<FeatureMatch> out(points.size());

  const SourceCells sc = source_cells(source, points);
  const std::vector<std::pair<int, int>>& cells = sc.cells;
  const std::vector<std::uint8_t> ok = allowed_cells(target, region);
  std::vector<int> tcells;
  for (std::size_t c = 0; c < ok.size(); ++c)
    if (ok[c]) tcells.push_back(static_cast<int>(c));
  if (cells.empty() || tcells.empty()) return out;

  const int ns = static_cast<int>(cells.size()), nt = static_cast<int>(tcells.size());
  MatF S(D, ns), T(D, nt);
  for (int s = 0; s < ns; ++s)
    std::copy_n(source.at(cells[s].first, cells[s].second), D, S.col(s).data());
  for (int t = 0; t < nt; ++t) std::copy_n(target.data.data() + tcells[t] * D, D, T.col(t).data());
  std::vector<Vec2> centres;
  if (o.ratio > 0)
    for (int t : tcells) centres.push_back(cell_center(target, t % target.width, t / target.width));
  const BestCosines b = best_cosines(S, T, o.ratio > 0 ? &centres : nullptr, o.ratio_radius);

  // Refine each source cell's best target and check it both ways.
  std::vector<Vec2> at(ns);
  std::vector<std::uint8_t> kept(ns, 1);
  parallel_for(static_cast<std::size_t>(ns), [&](std::size_t lo, std::size_t hi) {
    for (std::size_t s = lo; s < hi; ++s) {
      const int tc = tcells[b.best_t[s]];
      const int ti = tc % target.width, tj = tc / target.width;
      if (o.mutual) {
        const auto [bi, bj] = cells[b.best_s[b.best_t[s]]];
        const Vec2 d =
            cell_center(source, bi, bj) - cell_center(source, cells[s].first, cells[s].second);
        kept[s] = d.norm() <= o.mutual_radius;
      }
      if (o.ratio > 0 && b.second_ts[s] > -std::numeric_limits<float>::infinity()) {
        const double best = std::sqrt(std::max(0.0, 2.0 - 2.0 * b.best_ts[s]));
        const double second = std::sqrt(std::max(0.0, 2.0 - 2.0 * b.second_ts[s]));
        kept[s] = kept[s] && best <= o.ratio * second;
      }
      const float* q = S.col(static_cast<Eigen::Index>(s)).data();
      at[s] = refine_match(target, ok, q, ti, tj, b.best_ts[s], o);
    }
  });
  for (std::size_t p = 0; p < points.size(); ++p) {
    const int s = sc.cell_of_point[p];
    const Vec2 offset = points[p] - cell_center(source, cells[s].first, cells[s].second);
    out[p] = {at[s] + offset, b.best_ts[s], static_cast<bool>(kept[s])};
  }
  return out;
}

}  // namespace a3syn
