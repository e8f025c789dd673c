#include "a3syn/corr/feature_matching.h"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <numeric>

#include "a3syn/core/errors.h"
#include "a3syn/core/median.h"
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

// Which (source cell, target cell) pairs the guided search admits: the target's centre within
// r of the source cell's expected match; every pair when r is 0.
struct Guide {
  double r = 0;
  std::vector<Vec2> expected;  //!< per source cell (with r > 0)
  bool admits(int source, const Vec2& target) const {
    return r <= 0 || (target - expected[static_cast<std::size_t>(source)]).squaredNorm() <= r * r;
  }
};

// Each source column's best target column (and cosine), and each target's best source; a
// source with no admitted target keeps -infinity (no match), a target with none keeps -1.
struct BestCosines {
  std::vector<int> best_t;
  std::vector<float> best_ts;
  std::vector<float> second_ts;  //!< best cosine beyond the ratio radius (with the ratio test)
  std::vector<int> best_s;
  std::vector<float> best_ss;
};

// The cells' centres, and the guide that says which of their pairs may match.
struct Candidates {
  std::vector<Vec2> sources;
  std::vector<Vec2> targets;
  Guide guide;
};

constexpr float lowest = -std::numeric_limits<float>::infinity();

BestCosines no_matches(int ns, int nt, bool ratio) {
  return {std::vector<int>(ns, 0), std::vector<float>(ns, lowest),
          std::vector<float>(ratio ? ns : 0, lowest), std::vector<int>(nt, -1),
          std::vector<float>(nt, lowest)};
}

// Each target column's best cosine in one block and the source it came from.
struct ColumnMaxima {
  std::vector<float> best;
  std::vector<int> source;
};

// One block C of the cosine matrix, rows the sources src, columns the targets tgt (both in
// increasing order; pairs the guide does not admit already at -infinity): each row's best
// (the first on ties: the lowest target) and, with the ratio test, its best beyond radius
// into b; each column's best (the lowest source on ties) returned for merge_columns.
ColumnMaxima block_maxima(const MatF& C, const std::vector<int>& src, const std::vector<int>& tgt,
                          const Candidates& cand, bool ratio, double radius, BestCosines& b) {
  const double r2 = radius * radius;
  const auto n = static_cast<Eigen::Index>(src.size()), m = static_cast<Eigen::Index>(tgt.size());
  for (Eigen::Index k = 0; k < n; ++k) {
    const int s = src[static_cast<std::size_t>(k)];
    Eigen::Index c = 0;
    b.best_ts[s] = C.row(k).maxCoeff(&c);
    b.best_t[s] = tgt[static_cast<std::size_t>(c)];
    if (!ratio) continue;
    const Vec2 at = cand.targets[static_cast<std::size_t>(b.best_t[s])];
    float second = lowest;
    for (Eigen::Index q = 0; q < m; ++q)
      if (C(k, q) > second &&
          (cand.targets[static_cast<std::size_t>(tgt[static_cast<std::size_t>(q)])] - at)
                  .squaredNorm() > r2)
        second = C(k, q);
    b.second_ts[s] = second;
  }
  ColumnMaxima cols{std::vector<float>(static_cast<std::size_t>(m)),
                    std::vector<int>(static_cast<std::size_t>(m))};
  for (Eigen::Index c = 0; c < m; ++c) {
    Eigen::Index k = 0;
    cols.best[static_cast<std::size_t>(c)] = C.col(c).maxCoeff(&k);
    cols.source[static_cast<std::size_t>(c)] = src[static_cast<std::size_t>(k)];
  }
  return cols;
}

// A block's column maxima into b: a higher cosine wins, an equal one the lower source.
void merge_columns(const ColumnMaxima& cols, const std::vector<int>& tgt, BestCosines& b) {
  for (std::size_t c = 0; c < tgt.size(); ++c) {
    const int t = tgt[c];
    const float v = cols.best[c];
    if (v > b.best_ss[t] || (v == b.best_ss[t] && v > lowest && cols.source[c] < b.best_s[t])) {
      b.best_ss[t] = v;
      b.best_s[t] = cols.source[c];
    }
  }
}

// Unguided cosines block by block, so the ns x nt matrix is never held whole.
//! \param ratio whether the ratio test's second best (beyond radius) is wanted
BestCosines best_cosines(const MatF& S, const MatF& T, const Candidates& cand, bool ratio,
                         double radius) {
  const int ns = static_cast<int>(S.cols()), nt = static_cast<int>(T.cols());
  BestCosines b = no_matches(ns, nt, ratio);
  std::vector<int> tgt(static_cast<std::size_t>(nt));
  std::iota(tgt.begin(), tgt.end(), 0);
  constexpr int block = 64;
  for (int s0 = 0; s0 < ns; s0 += block) {
    const int n = std::min(block, ns - s0);
    std::vector<int> src(static_cast<std::size_t>(n));
    std::iota(src.begin(), src.end(), s0);
    const MatF C = S.middleCols(s0, n).transpose() * T;  // n x nt
    merge_columns(block_maxima(C, src, tgt, cand, ratio, radius, b), tgt, b);
  }
  return b;
}

// The data one pass of the matcher reads.
struct Pass {
  const FeatureMap& source;
  const FeatureMap& target;
  const SourceCells& sc;
  const std::vector<int>& tcells;
  const std::vector<std::uint8_t>& ok;
  const MatF& S;
  const MatF& T;
};

// The guided search's products tile by tile: the sources whose expected matches fall in one
// tile of the target grid against only the target cells their discs can reach, a few hundred
// instead of the whole region. The kept maxima are those of the full product: a pair outside
// the box is outside every disc of the tile, and ties resolve to the lowest index as there
// (row maxima scan the box's targets in index order, column maxima keep the lowest source).
BestCosines best_cosines_guided(const Pass& p, const Candidates& cand, bool ratio, double radius) {
  const FeatureMap& grid = p.target;
  const int ns = static_cast<int>(p.S.cols()), nt = static_cast<int>(p.T.cols());
  BestCosines b = no_matches(ns, nt, ratio);
  std::vector<int> column(grid.cell_count(), -1);  // target cell -> its column of T
  for (int t = 0; t < nt; ++t) column[static_cast<std::size_t>(p.tcells[t])] = t;
  // Tiles of 8 x 8 cells by expected position; each tile's sources in index order.
  constexpr int tile = 8;
  std::map<std::pair<int, int>, std::vector<int>> tiles;
  for (int s = 0; s < ns; ++s) {
    const Vec2& e = cand.guide.expected[static_cast<std::size_t>(s)];
    tiles[{static_cast<int>(std::floor(e.x() / (tile * grid.cell_x))),
           static_cast<int>(std::floor(e.y() / (tile * grid.cell_y)))}]
        .push_back(s);
  }
  std::vector<const std::vector<int>*> groups;
  groups.reserve(tiles.size());
  for (const auto& [key, members] : tiles) groups.push_back(&members);
  std::vector<std::vector<int>> targets(groups.size());
  std::vector<ColumnMaxima> cols(groups.size());
  const double r = cand.guide.r;
  const auto cell = [](double v, double size, int n) {
    return std::clamp(static_cast<int>(std::floor(v / size)), 0, n - 1);
  };
  parallel_for(groups.size(), [&](std::size_t lo, std::size_t hi) {
    for (std::size_t g = lo; g < hi; ++g) {
      const std::vector<int>& src = *groups[g];
      double x0 = std::numeric_limits<double>::infinity(), y0 = x0, x1 = -x0, y1 = -x0;
      for (const int s : src) {
        const Vec2& e = cand.guide.expected[static_cast<std::size_t>(s)];
        x0 = std::min(x0, e.x() - r);
        x1 = std::max(x1, e.x() + r);
        y0 = std::min(y0, e.y() - r);
        y1 = std::max(y1, e.y() + r);
      }
      // The box's cells, one of margin (a centre on the rim is admitted), in index order.
      std::vector<int>& tgt = targets[g];
      for (int j = cell(y0 - grid.cell_y, grid.cell_y, grid.height);
           j <= cell(y1 + grid.cell_y, grid.cell_y, grid.height); ++j)
        for (int i = cell(x0 - grid.cell_x, grid.cell_x, grid.width);
             i <= cell(x1 + grid.cell_x, grid.cell_x, grid.width); ++i)
          if (const int t = column[static_cast<std::size_t>(j) * grid.width + i]; t >= 0)
            tgt.push_back(t);
      if (tgt.empty()) continue;
      const auto n = static_cast<Eigen::Index>(src.size());
      const auto m = static_cast<Eigen::Index>(tgt.size());
      MatF Sg(p.S.rows(), n), Tg(p.T.rows(), m);
      for (Eigen::Index k = 0; k < n; ++k) Sg.col(k) = p.S.col(src[static_cast<std::size_t>(k)]);
      for (Eigen::Index c = 0; c < m; ++c) Tg.col(c) = p.T.col(tgt[static_cast<std::size_t>(c)]);
      MatF C = Sg.transpose() * Tg;  // n x m
      for (Eigen::Index k = 0; k < n; ++k)
        for (Eigen::Index c = 0; c < m; ++c)
          if (!cand.guide.admits(
                  src[static_cast<std::size_t>(k)],
                  cand.targets[static_cast<std::size_t>(tgt[static_cast<std::size_t>(c)])]))
            C(k, c) = lowest;
      cols[g] = block_maxima(C, src, tgt, cand, ratio, radius, b);  // rows: this tile's own
    }
  });
  for (std::size_t g = 0; g < groups.size(); ++g) merge_columns(cols[g], targets[g], b);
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

// Per source cell: its refined target pixel, cosine and whether it passed the checks.
struct CellMatches {
  std::vector<Vec2> at;
  std::vector<float> score;
  std::vector<std::uint8_t> kept;
};

// Each source cell's best admitted target, refined and checked both ways.
CellMatches match_cells(const Pass& p, const Candidates& cand, const FeatureMatchOptions& o) {
  const BestCosines b = cand.guide.r > 0
                            ? best_cosines_guided(p, cand, o.ratio > 0, o.ratio_radius)
                            : best_cosines(p.S, p.T, cand, o.ratio > 0, o.ratio_radius);
  const int ns = static_cast<int>(p.sc.cells.size());
  CellMatches m{std::vector<Vec2>(ns, Vec2::Zero()), b.best_ts, std::vector<std::uint8_t>(ns, 0)};
  parallel_for(static_cast<std::size_t>(ns), [&](std::size_t lo, std::size_t hi) {
    for (std::size_t s = lo; s < hi; ++s) {
      if (b.best_ts[s] == lowest) continue;  // guided: no region cell near the prediction
      const int tc = p.tcells[b.best_t[s]];
      const int ti = tc % p.target.width, tj = tc / p.target.width;
      bool keep = true;
      if (o.mutual) {
        const Vec2 d = cand.sources[b.best_s[b.best_t[s]]] - cand.sources[s];
        keep = d.norm() <= o.mutual_radius;
      }
      if (o.ratio > 0 && b.second_ts[s] > lowest) {
        const double best = std::sqrt(std::max(0.0, 2.0 - 2.0 * b.best_ts[s]));
        const double second = std::sqrt(std::max(0.0, 2.0 - 2.0 * b.second_ts[s]));
        keep = keep && best <= o.ratio * second;
      }
      m.kept[s] = keep;
      const float* q = p.S.col(static_cast<Eigen::Index>(s)).data();
      m.at[s] = refine_match(p.target, p.ok, q, ti, tj, b.best_ts[s], o);
    }
  });
  return m;
}

// The guided search's global shift (FeatureMatchOptions::search_centre).
Vec2 search_shift(const Pass& p, const Candidates& unguided, const FeatureMatchOptions& o) {
  if (o.search_centre == SearchCentre::source) return Vec2::Zero();
  if (o.search_centre == SearchCentre::region) {
    Vec2 s = Vec2::Zero(), t = Vec2::Zero();
    for (const Vec2& c : unguided.sources) s += c;
    for (const Vec2& c : unguided.targets) t += c;
    return t / static_cast<double>(unguided.targets.size()) -
           s / static_cast<double>(unguided.sources.size());
  }
  const CellMatches first = match_cells(p, unguided, o);
  std::vector<double> dx, dy;
  for (std::size_t s = 0; s < first.at.size(); ++s)
    if (first.kept[s]) {
      dx.push_back(first.at[s].x() - unguided.sources[s].x());
      dy.push_back(first.at[s].y() - unguided.sources[s].y());
    }
  if (dx.empty()) return Vec2::Zero();  // nothing agreed: predict no motion
  return {upper_median(dx), upper_median(dy)};
}

// Each source cell's expected match: the mean over its points of their expected targets less
// their offsets from the cell's centre, or the cell's centre plus the search_centre shift.
std::vector<Vec2> expected_cells(const Pass& p, const Candidates& unguided,
                                 const FeatureMatchOptions& o, const std::vector<Vec2>& points,
                                 const std::vector<Vec2>* expected) {
  const std::size_t ns = unguided.sources.size();
  std::vector<Vec2> e(ns, Vec2::Zero());
  if (!expected) {
    const Vec2 shift = search_shift(p, unguided, o);
    for (std::size_t s = 0; s < ns; ++s) e[s] = unguided.sources[s] + shift;
    return e;
  }
  std::vector<int> n(ns, 0);
  for (std::size_t k = 0; k < points.size(); ++k) {
    const auto s = static_cast<std::size_t>(p.sc.cell_of_point[k]);
    e[s] += (*expected)[k] - (points[k] - unguided.sources[s]);
    ++n[s];
  }
  for (std::size_t s = 0; s < ns; ++s) e[s] /= n[s];  // every cell holds a point
  return e;
}

}  // namespace

SearchCentre search_centre_from_name(const std::string& name) {
  if (name == "source") return SearchCentre::source;
  if (name == "median") return SearchCentre::median;
  if (name == "region") return SearchCentre::region;
  throw InvalidInput("feature matching: unknown search centre '" + name +
                     "' (source, median, region)");
}

std::string search_centre_name(SearchCentre c) {
  if (c == SearchCentre::source) return "source";
  return c == SearchCentre::median ? "median" : "region";
}

std::vector<FeatureMatch> match_features(const FeatureMap& source, const std::vector<Vec2>& points,
                                         const FeatureMap& target, const Image* region,
                                         const FeatureMatchOptions& o,
                                         const std::vector<Vec2>* expected) {
  if (source.dim != target.dim || source.dim <= 0)
    throw InvalidInput("feature matching: descriptor lengths differ (" +
                       std::to_string(source.dim) + " and " + std::to_string(target.dim) + ")");
  if (region && (region->channels != 1 || region->empty()))
    throw InvalidInput("feature matching: the region must be a one-channel mask");
  if (o.window < 0 || !(o.temperature > 0) || !(o.mutual_radius >= 0) || !(o.ratio >= 0) ||
      !(o.ratio_radius >= 0) || !(o.search_px >= 0))
    throw InvalidInput(
        "feature matching: window >= 0, temperature > 0, mutual radius, ratio, ratio radius and "
        "search radius >= 0");
  if (expected && expected->size() != points.size())
    throw InvalidInput("feature matching: " + std::to_string(expected->size()) +
                       " expected targets for " + std::to_string(points.size()) + " points");
  if (expected)
    for (const Vec2& e : *expected)
      if (!e.allFinite()) throw InvalidInput("feature matching: an expected target is not finite");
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
  Candidates cand;
  for (int s = 0; s < ns; ++s) {
    std::copy_n(source.at(cells[s].first, cells[s].second), D, S.col(s).data());
    cand.sources.push_back(cell_center(source, cells[s].first, cells[s].second));
  }
  for (int t = 0; t < nt; ++t) {
    std::copy_n(target.data.data() + tcells[t] * D, D, T.col(t).data());
    cand.targets.push_back(cell_center(target, tcells[t] % target.width, tcells[t] / target.width));
  }
  const Pass pass{source, target, sc, tcells, ok, S, T};
  if (o.search_px > 0) cand.guide = {o.search_px, expected_cells(pass, cand, o, points, expected)};
  const CellMatches m = match_cells(pass, cand, o);
  for (std::size_t p = 0; p < points.size(); ++p) {
    const int s = sc.cell_of_point[p];
    const Vec2 offset = points[p] - cand.sources[static_cast<std::size_t>(s)];
    const double score = m.score[s] == lowest ? 0.0 : m.score[s];  // guided: no candidate
    out[p] = {m.at[s] + offset, score, static_cast<bool>(m.kept[s])};
  }
  return out;
}

}  // namespace a3syn
