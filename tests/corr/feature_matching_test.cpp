// Feature maps and their matching on synthetic images with a known answer: a smooth random
// texture shifted by whole pixels is found at the shift; the region restricts where matches
// may land; descriptors are unit vectors of the documented length.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "a3syn/core/errors.h"
#include "a3syn/corr/classical_features.h"
#include "a3syn/corr/feature_matching.h"

using namespace a3syn;

namespace {

//! Grey plus random signed coloured Gaussian blobs: smooth, textured everywhere. Drawn at (x - dx,
//! y - dy).
Image blobs(int size, int dx, int dy) {
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> u(0, 1);
  struct Blob {
    double x, y, s, r, g, b;
  };
  std::vector<Blob> bs;
  bs.reserve(300);
  for (int k = 0; k < 300; ++k)
    bs.push_back({u(rng) * size * 1.4 - 0.2 * size, u(rng) * size * 1.4 - 0.2 * size,
                  2 + 6 * u(rng), u(rng), u(rng), u(rng)});
  Image im(size, size, 3);
  for (int y = 0; y < size; ++y)
    for (int x = 0; x < size; ++x) {
      double c[3] = {0.5, 0.5, 0.5};
      for (const Blob& b : bs) {
        const double e = std::exp(
            -((x - dx - b.x) * (x - dx - b.x) + (y - dy - b.y) * (y - dy - b.y)) / (2 * b.s * b.s));
        c[0] += 0.5 * e * (b.r - 0.5);  // signed around grey: rarely clipped flat
        c[1] += 0.5 * e * (b.g - 0.5);
        c[2] += 0.5 * e * (b.b - 0.5);
      }
      for (int k = 0; k < 3; ++k)
        im.at(x, y, k) = static_cast<std::uint8_t>(std::clamp(c[k], 0.0, 1.0) * 255);
    }
  return im;
}

}  // namespace

TEST(ClassicalFeatures, ShapesAndUnitDescriptors) {
  const Image im = blobs(64, 0, 0);
  ClassicalFeatureOptions o;
  const FeatureMap m = classical_features(im, nullptr, o);
  EXPECT_EQ(m.width, 32);
  EXPECT_EQ(m.height, 32);
  EXPECT_EQ(m.dim, classical_feature_dim(o));
  EXPECT_EQ(m.dim, 4 * 5 * 11);  // scales x (cell + 4 ring samples) x (Lab + 8 bins)
  EXPECT_EQ(m.data.size(), m.cell_count() * m.dim);
  for (int j = 0; j < m.height; j += 7)
    for (int i = 0; i < m.width; i += 5) {
      double n = 0;
      for (int k = 0; k < m.dim; ++k) n += m.at(i, j)[k] * m.at(i, j)[k];
      EXPECT_NEAR(n, 1.0, 1e-4);
    }
  EXPECT_EQ(cell_center(m, 3, 4), Vec2(7, 9));
  EXPECT_THROW(classical_features(Image(), nullptr, o), InvalidInput);
  const Image bad_mask(10, 10, 1);
  EXPECT_THROW(classical_features(im, &bad_mask, o), InvalidInput);
}

TEST(FeatureMatching, FindsAKnownShift) {
  const int dx = 7, dy = -4;
  const Image a = blobs(96, 0, 0), b = blobs(96, dx, dy);
  ClassicalFeatureOptions o;
  o.stride = 1;
  const FeatureMap fa = classical_features(a, nullptr, o), fb = classical_features(b, nullptr, o);
  std::vector<Vec2> pts;
  for (int y = 20; y < 76; y += 6)
    for (int x = 20; x < 76; x += 6) pts.push_back(Vec2(x + 0.5, y + 0.5));
  const std::vector<FeatureMatch> m = match_features(fa, pts, fb, nullptr);
  int close = 0;
  for (std::size_t k = 0; k < pts.size(); ++k) {
    ASSERT_TRUE(m[k].kept);
    close += (m[k].pixel - (pts[k] + Vec2(dx, dy))).norm() < 1.0;
  }
  EXPECT_GT(close, static_cast<int>(0.9 * pts.size())) << close << " of " << pts.size();
}

TEST(FeatureMatching, RegionRestrictsTheTargets) {
  const Image a = blobs(64, 0, 0);
  const FeatureMap f = classical_features(a, nullptr);
  Image region(64, 64, 1, 0);
  for (int y = 0; y < 64; ++y)
    for (int x = 40; x < 64; ++x) region.at(x, y) = 255;
  const std::vector<Vec2> pts = {Vec2(10.5, 30.5), Vec2(50.5, 20.5)};
  FeatureMatchOptions o;
  o.window = 0;
  const std::vector<FeatureMatch> m = match_features(f, pts, f, &region, o);
  EXPECT_GE(m[0].pixel.x(), 40.0);  // its own spot is outside the region
  EXPECT_LT((m[1].pixel - pts[1]).norm(), 1.0)
      << m[1].pixel.transpose() << " " << m[1].score;  // inside: found itself
  EXPECT_NEAR(m[1].score, 1.0, 1e-4);
  const Image empty(64, 64, 1, 0);
  EXPECT_FALSE(match_features(f, pts, f, &empty)[0].kept);
  FeatureMap other = f;
  other.dim = 3;
  EXPECT_THROW(match_features(f, pts, other, nullptr), InvalidInput);
}

namespace {

std::vector<Vec2> grid_points(int lo, int hi, int step) {
  std::vector<Vec2> pts;
  for (int y = lo; y < hi; y += step)
    for (int x = lo; x < hi; x += step) pts.push_back(Vec2(x + 0.5, y + 0.5));
  return pts;
}

int near_shift(const std::vector<FeatureMatch>& m, const std::vector<Vec2>& pts, const Vec2& d,
               double tol) {
  int n = 0;
  for (std::size_t k = 0; k < pts.size(); ++k)
    n += m[k].kept && (m[k].pixel - (pts[k] + d)).norm() < tol;
  return n;
}

}  // namespace

// A decoy: the target holds an exact copy of the source's patch 56 px to the right, and the
// patch itself, in place, under noise. Unguided, the copy wins; a search within 10 px of the
// source pixel finds the noisy original.
TEST(FeatureMatching, GuidedSearchDropsAFarDecoy) {
  const Image a = blobs(128, 0, 0);
  Image b = a;
  std::mt19937 rng(5);
  std::uniform_int_distribution<int> noise(-24, 24);
  for (int y = 4; y < 60; ++y)
    for (int x = 4; x < 60; ++x)
      for (int k = 0; k < 3; ++k) {
        b.at(x + 56, y, k) = a.at(x, y, k);
        b.at(x, y, k) = static_cast<std::uint8_t>(std::clamp(a.at(x, y, k) + noise(rng), 0, 255));
      }
  ClassicalFeatureOptions fo;
  fo.stride = 1;
  const FeatureMap fa = classical_features(a, nullptr, fo), fb = classical_features(b, nullptr, fo);
  const std::vector<Vec2> pts = grid_points(22, 42, 4);
  FeatureMatchOptions o;
  o.mutual = false;
  const std::vector<FeatureMatch> off = match_features(fa, pts, fb, nullptr, o);
  const int n = static_cast<int>(pts.size());
  EXPECT_GT(near_shift(off, pts, Vec2(56, 0), 1.5), n / 2);  // the decoy draws them
  o.search_px = 10;
  o.search_centre = SearchCentre::source;
  const std::vector<FeatureMatch> on = match_features(fa, pts, fb, nullptr, o);
  EXPECT_GT(near_shift(on, pts, Vec2(0, 0), 1.5), 9 * n / 10);
  for (const FeatureMatch& f : on) EXPECT_LE(f.pixel.x(), 56.0);
}

// The whole object moved 24 px: a search of 6 px around the source pixel cannot reach it,
// around the median displacement of an unguided pass, or the region's centroid shift, it does.
TEST(FeatureMatching, GuidedSearchFollowsAGlobalShift) {
  const int dx = 24, dy = 8;
  const Image a = blobs(112, 0, 0), b = blobs(112, dx, dy);
  ClassicalFeatureOptions fo;
  fo.stride = 1;
  const FeatureMap fa = classical_features(a, nullptr, fo), fb = classical_features(b, nullptr, fo);
  const std::vector<Vec2> pts = grid_points(30, 62, 4);
  const int n = static_cast<int>(pts.size());
  FeatureMatchOptions o;
  o.search_px = 6;
  o.search_centre = SearchCentre::source;
  const std::vector<FeatureMatch> near = match_features(fa, pts, fb, nullptr, o);
  EXPECT_EQ(near_shift(near, pts, Vec2(dx, dy), 1.5), 0);
  for (std::size_t k = 0; k < pts.size(); ++k)
    EXPECT_LE((near[k].pixel - pts[k]).norm(), 6 + 2 * std::sqrt(2.0) + 0.5);  // + the window
  o.search_centre = SearchCentre::median;
  EXPECT_GT(near_shift(match_features(fa, pts, fb, nullptr, o), pts, Vec2(dx, dy), 1.5),
            9 * n / 10);
  // The region: the source points' square, moved by the shift.
  Image region(112, 112, 1, 0);
  for (int y = 30 + dy; y < 62 + dy; ++y)
    for (int x = 30 + dx; x < 62 + dx; ++x) region.at(x, y) = 255;
  o.search_centre = SearchCentre::region;
  EXPECT_GT(near_shift(match_features(fa, pts, fb, &region, o), pts, Vec2(dx, dy), 1.5),
            9 * n / 10);
  o.search_px = -1;
  EXPECT_THROW(match_features(fa, pts, fb, nullptr, o), InvalidInput);
  EXPECT_EQ(search_centre_from_name(search_centre_name(SearchCentre::region)),
            SearchCentre::region);
  EXPECT_THROW(search_centre_from_name("elsewhere"), InvalidInput);
}

// The guided search against a brute force over every admitted pair. The descriptors are
// small integers, so every cosine is exact and ties are many: the matcher must keep the lowest
// target of a source's best and the lowest source of a target's best, as the full product
// does, with sources at scattered expected positions (the kinematic repair's), a region with
// holes, and cells of 2 px.
TEST(FeatureMatching, GuidedSearchIsTheBruteForceOverTheAdmittedPairs) {
  std::mt19937 rng(11);
  std::uniform_int_distribution<int> value(-1, 1);
  auto random_map = [&](int w, int h) {
    FeatureMap m;
    m.width = w;
    m.height = h;
    m.dim = 3;
    m.cell_x = m.cell_y = 2;
    m.data.resize(m.cell_count() * 3);
    for (float& v : m.data) v = static_cast<float>(value(rng));
    return m;
  };
  const FeatureMap source = random_map(40, 30), target = random_map(40, 30);
  Image region(80, 60, 1, 0);
  for (int y = 0; y < 60; ++y)
    for (int x = 0; x < 80; ++x) region.at(x, y) = (x / 6 + y / 10) % 4 == 3 ? 0 : 255;
  std::uniform_real_distribution<double> px(0, 80), py(0, 60), jitter(-9, 9);
  std::vector<Vec2> pts, expected;
  for (int k = 0; k < 300; ++k) {
    pts.emplace_back(px(rng), py(rng));
    expected.push_back(pts.back() + Vec2(jitter(rng), jitter(rng)));
  }
  FeatureMatchOptions o;
  o.window = 0;  // the best cell's centre itself
  o.search_px = 7;
  const std::vector<FeatureMatch> m = match_features(source, pts, target, &region, o, &expected);

  // The brute force, per source cell (the matcher's unit: a cell's points share its match).
  auto cell_index = [](const FeatureMap& f, const Vec2& p) {
    int i = 0, j = 0;
    cell_of(f, p, i, j);
    return j * f.width + i;
  };
  auto cosine = [](const FeatureMap& a, int ca, const FeatureMap& b, int cb) {
    float s = 0;
    for (int d = 0; d < a.dim; ++d)
      s += a.data[static_cast<std::size_t>(ca) * a.dim + d] *
           b.data[static_cast<std::size_t>(cb) * b.dim + d];
    return s;
  };
  std::vector<int> cells;  // distinct source cells, in order of first point
  std::vector<Vec2> cell_expected;
  std::vector<int> points_in;
  std::vector<int> cell_of_point;
  for (std::size_t k = 0; k < pts.size(); ++k) {
    const int c = cell_index(source, pts[k]);
    auto it = std::find(cells.begin(), cells.end(), c);
    if (it == cells.end()) {
      cells.push_back(c);
      cell_expected.push_back(Vec2::Zero());
      points_in.push_back(0);
      it = cells.end() - 1;
    }
    const auto s = static_cast<std::size_t>(it - cells.begin());
    const Vec2 centre = cell_center(source, c % source.width, c / source.width);
    cell_expected[s] += expected[k] - (pts[k] - centre);
    ++points_in[s];
    cell_of_point.push_back(static_cast<int>(s));
  }
  for (std::size_t s = 0; s < cells.size(); ++s) cell_expected[s] /= points_in[s];
  auto admitted = [&](std::size_t s, int t) {
    const Vec2 c = cell_center(target, t % target.width, t / target.width);
    const Vec2 at(std::clamp(static_cast<int>(c.x()), 0, 79),
                  std::clamp(static_cast<int>(c.y()), 0, 59));
    return region.at(static_cast<int>(at.x()), static_cast<int>(at.y())) >= 128 &&
           (c - cell_expected[s]).squaredNorm() <= o.search_px * o.search_px;
  };
  const int nt = static_cast<int>(target.cell_count());
  int kept = 0, checked = 0;
  for (std::size_t k = 0; k < pts.size(); ++k) {
    const auto s = static_cast<std::size_t>(cell_of_point[k]);
    int best = -1;
    float best_cos = 0;
    for (int t = 0; t < nt; ++t)
      if (admitted(s, t) && (best < 0 || cosine(source, cells[s], target, t) > best_cos)) {
        best = t;
        best_cos = cosine(source, cells[s], target, t);
      }
    if (best < 0) {
      EXPECT_FALSE(m[k].kept) << k;
      continue;
    }
    // The target's own best source among the sources that admit it.
    int back = -1;
    float back_cos = 0;
    for (std::size_t r = 0; r < cells.size(); ++r)
      if (admitted(r, best) && (back < 0 || cosine(source, cells[r], target, best) > back_cos)) {
        back = static_cast<int>(r);
        back_cos = cosine(source, cells[r], target, best);
      }
    const auto centre = [](const FeatureMap& f, int c) {
      return cell_center(f, c % f.width, c / f.width);
    };
    const bool mutual =
        (centre(source, cells[static_cast<std::size_t>(back)]) - centre(source, cells[s])).norm() <=
        o.mutual_radius;
    const Vec2 want = centre(target, best) + (pts[k] - centre(source, cells[s]));
    EXPECT_EQ(m[k].kept, mutual) << k;
    EXPECT_LT((m[k].pixel - want).norm(), 1e-9) << k;
    EXPECT_EQ(m[k].score, best_cos) << k;
    kept += m[k].kept;
    ++checked;
  }
  EXPECT_GT(checked, 250);  // nearly every point has an admitted target
  EXPECT_GT(kept, 30);      // and the mutual check keeps some
}
