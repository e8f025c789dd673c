// The classical extractor's rules for relit proposals (docs/features.md): background
// suppression, unsigned gradient directions and the matcher's ratio test, each on a synthetic
// pair with a known answer.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <functional>
#include <random>

#include "a3syn/core/errors.h"
#include "a3syn/corr/classical_features.h"
#include "a3syn/corr/feature_matching.h"
#include "a3syn/render/color.h"

using namespace a3syn;

namespace {

//! Smooth random colour texture in [0, 1], fixed to the object (evaluated at object coordinates).
struct Texture {
  struct Blob {
    double x, y, s, r, g, b;
  };
  std::vector<Blob> bs;
  explicit Texture(int size) {
    std::mt19937 rng(5);
    std::uniform_real_distribution<double> u(0, 1);
    for (int k = 0; k < 250; ++k)
      bs.push_back({u(rng) * size, u(rng) * size, 2 + 5 * u(rng), u(rng), u(rng), u(rng)});
  }
  void at(double x, double y, double c[3]) const {
    c[0] = c[1] = c[2] = 0.5;
    for (const Blob& b : bs) {
      const double e = std::exp(-((x - b.x) * (x - b.x) + (y - b.y) * (y - b.y)) / (2 * b.s * b.s));
      c[0] += 0.45 * e * (b.r - 0.5);
      c[1] += 0.45 * e * (b.g - 0.5);
      c[2] += 0.45 * e * (b.b - 0.5);
    }
  }
};

constexpr int kSize = 96;

bool inside(double x, double y) {  // an ellipse with a leg: the object's silhouette
  const double ex = (x - 48) / 26, ey = (y - 44) / 18;
  return ex * ex + ey * ey <= 1 || (x >= 56 && x <= 62 && y >= 44 && y <= 80);
}

//! The object moved by (dx, dy), each colour channel times gain, on a flat background.
Image object_on(int dx, int dy, const double gain[3], const std::uint8_t background[3]) {
  const Texture tex(kSize);
  Image im(kSize, kSize, 3);
  for (int y = 0; y < kSize; ++y)
    for (int x = 0; x < kSize; ++x) {
      const bool in = inside(x - dx, y - dy);
      double c[3];
      tex.at(x - dx, y - dy, c);
      for (int k = 0; k < 3; ++k)
        im.at(x, y, k) = in ? static_cast<std::uint8_t>(std::clamp(c[k] * gain[k], 0.0, 1.0) * 255)
                            : background[k];
    }
  return im;
}

//! The object's pixels grown by 14 px: the repaint region (it holds both poses).
Image region_of() {
  Image r(kSize, kSize, 1, 0);
  for (int y = 0; y < kSize; ++y)
    for (int x = 0; x < kSize; ++x)
      for (int d = 0; d < 360 && !r.at(x, y); d += 15) {
        const double a = d * 3.14159265358979 / 180;
        for (double s = 0; s <= 14 && !r.at(x, y); s += 2)
          if (inside(x + s * std::cos(a), y + s * std::sin(a))) r.at(x, y) = 255;
      }
  return r;
}

//! Fraction of points whose kept match lies within tol px of the shifted point, and the
//! fraction kept.
void score(const std::vector<FeatureMatch>& m, const std::vector<Vec2>& pts, Vec2 shift, double tol,
           double& close, double& kept) {
  int c = 0, k = 0;
  for (std::size_t i = 0; i < pts.size(); ++i) {
    if (!m[i].kept) continue;
    ++k;
    c += (m[i].pixel - (pts[i] + shift)).norm() <= tol;
  }
  close = k ? static_cast<double>(c) / k : 0;
  kept = static_cast<double>(k) / pts.size();
}

}  // namespace

TEST(ClassicalRelight, BackgroundSuppressionMatchesARelitPairWithAKnownShift) {
  const double plain[3] = {1, 1, 1}, tint[3] = {1.15, 0.95, 0.8};
  const std::uint8_t white[3] = {255, 255, 255}, blue[3] = {30, 50, 150};
  const int dx = 5, dy = -3;
  const Image a = object_on(0, 0, plain, white), b = object_on(dx, dy, tint, blue);
  const Image region = region_of();
  std::vector<Vec2> pts;  // every object pixel on a 3 px grid, the silhouette's included
  for (int y = 0; y < kSize; y += 3)
    for (int x = 0; x < kSize; x += 3)
      if (inside(x, y)) pts.push_back(Vec2(x + 0.5, y + 0.5));
  ClassicalFeatureOptions o;
  o.scales = {0.04, 0.08, 0.16};
  o.background_delta_e = 3;
  o.signed_orientation = false;
  const FeatureMap fa = classical_features(a, &region, o), fb = classical_features(b, &region, o);
  double close = 0, kept = 0;
  score(match_features(fa, pts, fb, &region), pts, Vec2(dx, dy), 2.0, close, kept);
  EXPECT_GT(close, 0.8) << "kept " << kept;
  EXPECT_GT(kept, 0.5);
  // The same pair without the two rules: the blue sky is half the region's statistics and the
  // silhouette's edges turn round, so fewer matches land (the rules are what this measures).
  ClassicalFeatureOptions d = o;
  d.background_delta_e = 0;
  d.signed_orientation = true;
  double close_d = 0, kept_d = 0;
  score(match_features(classical_features(a, &region, d), pts, classical_features(b, &region, d),
                       &region),
        pts, Vec2(dx, dy), 2.0, close_d, kept_d);
  EXPECT_GT(close * kept, close_d * kept_d)
      << "with " << close << " x " << kept << ", without " << close_d << " x " << kept_d;

  // Background cells (the sky) get no descriptor, object cells a unit one.
  const float* sky = fb.at(24, 9);  // (49, 19): 4 px above the top, in the region
  const float* body = fb.at(48 / 2, 44 / 2);
  double ns = 0, nb = 0;
  for (int k = 0; k < fb.dim; ++k) ns += sky[k] * sky[k], nb += body[k] * body[k];
  EXPECT_EQ(ns, 0.0);
  EXPECT_NEAR(nb, 1.0, 1e-4);
}

TEST(ClassicalRelight, UnsignedDirectionsReadAnEdgeTheSameOnEitherBackground) {
  // A vertical edge, dark object left of a bright background, and the same object before a
  // darker background: the edge's gradient points the other way.
  Image a(32, 32, 3), b(32, 32, 3);
  for (int y = 0; y < 32; ++y)
    for (int x = 0; x < 32; ++x)
      for (int k = 0; k < 3; ++k) {
        a.at(x, y, k) = x < 16 ? 100 : 230;
        b.at(x, y, k) = x < 16 ? 100 : 20;
      }
  ClassicalFeatureOptions o;
  o.scales = {0.1};
  o.colour_weight = 0;  // the gradient channels alone
  const auto cosine = [&](const ClassicalFeatureOptions& opt) {
    const FeatureMap fa = classical_features(a, nullptr, opt),
                     fb = classical_features(b, nullptr, opt);
    double c = 0;
    for (int k = 0; k < fa.dim; ++k) c += fa.at(8, 8)[k] * fb.at(8, 8)[k];
    return c;
  };
  EXPECT_LT(cosine(o), 0.5);
  o.signed_orientation = false;
  EXPECT_GT(cosine(o), 0.99);
}

TEST(ClassicalRelight, RatioTestDropsMatchesWithATwinElsewhere) {
  const double plain[3] = {1, 1, 1};
  const std::uint8_t grey[3] = {128, 128, 128};
  const Image a = object_on(0, 0, plain, grey);
  Image b = a;
  for (int y = 30; y < 58; ++y)  // a twin of the ellipse's right part, 40 px to the left
    for (int x = 44; x < 70; ++x)
      for (int k = 0; k < 3; ++k) b.at(x - 40, y, k) = a.at(x, y, k);
  ClassicalFeatureOptions o;
  o.scales = {0.04};
  o.stride = 1;
  const FeatureMap fa = classical_features(a, nullptr, o), fb = classical_features(b, nullptr, o);
  const std::vector<Vec2> twin = {Vec2(55.5, 40.5), Vec2(58.5, 45.5)},
                          single = {Vec2(40.5, 56.5), Vec2(59.5, 70.5)};
  FeatureMatchOptions m;
  m.mutual = false;
  std::vector<Vec2> pts = twin;
  pts.insert(pts.end(), single.begin(), single.end());
  const std::vector<FeatureMatch> off = match_features(fa, pts, fb, nullptr, m);
  for (const FeatureMatch& f : off) EXPECT_TRUE(f.kept);
  m.ratio = 0.8;
  const std::vector<FeatureMatch> on = match_features(fa, pts, fb, nullptr, m);
  EXPECT_FALSE(on[0].kept);
  EXPECT_FALSE(on[1].kept);
  EXPECT_TRUE(on[2].kept);
  EXPECT_TRUE(on[3].kept);
  EXPECT_LT((on[2].pixel - pts[2]).norm(), 1.0);
}

namespace {
//! The object in place, its linear albedo (the texture read as sRGB) times a per-pixel
//! Lambert-like shading and a per-channel tint, on white: what a light change does to a render.
Image shaded(const std::function<double(int, int)>& shading, const double tint[3]) {
  const Texture tex(kSize);
  Image im(kSize, kSize, 3, 255);
  for (int y = 0; y < kSize; ++y)
    for (int x = 0; x < kSize; ++x) {
      if (!inside(x, y)) continue;
      double c[3];
      tex.at(x, y, c);
      for (int k = 0; k < 3; ++k) {
        const double albedo =
            srgb8_to_linear(static_cast<std::uint8_t>(std::clamp(c[k], 0.0, 1.0) * 255));
        im.at(x, y, k) = linear_to_srgb8(std::min(1.0, albedo * shading(x, y) * tint[k]));
      }
    }
  return im;
}

//! Mean cosine of the two maps' descriptors over the object's cells.
double mean_cosine(const FeatureMap& a, const FeatureMap& b) {
  double sum = 0;
  int n = 0;
  for (int j = 0; j < a.height; ++j)
    for (int i = 0; i < a.width; ++i) {
      const Vec2 c = cell_center(a, i, j);
      if (!inside(c.x(), c.y())) continue;
      double d = 0;
      for (int k = 0; k < a.dim; ++k) d += a.at(i, j)[k] * b.at(i, j)[k];
      sum += d;
      ++n;
    }
  return sum / n;
}
}  // namespace

TEST(ClassicalRelight, LogChromaticityIgnoresALightChange) {
  // The same flat-shaded object (facets of 6 px, each its own normal) under a light from the
  // left and, tinted, from the right: lightness and its gradients change at every facet edge,
  // the chromaticity nowhere. With lightness weighted out, the log-chromaticity descriptor of
  // every cell stays (nearly) what it was; CIE Lab's does not.
  std::mt19937 rng(9);
  std::normal_distribution<double> g(0, 1);
  std::vector<Vec3> normal;
  for (int k = 0; k < 16 * 16; ++k) normal.push_back(Vec3(g(rng), g(rng), 2.0).normalized());
  const auto lambert = [&](const Vec3& light) {
    return [&normal, light](int x, int y) {
      const Vec3& n = normal[static_cast<std::size_t>(y / 6 * 16 + x / 6)];
      return 0.35 + 0.7 * std::max(0.0, n.dot(light.normalized()));
    };
  };
  const double plain[3] = {1, 1, 1}, tint[3] = {1.2, 0.95, 0.8};
  const Image a = shaded(lambert(Vec3(-1, 0.3, 0.6)), plain);
  const Image b = shaded(lambert(Vec3(1, -0.2, 0.6)), tint);
  const Image region = region_of();
  ClassicalFeatureOptions lab, chroma;
  lab.scales = chroma.scales = {0.04, 0.08};
  chroma.log_chroma = true;
  chroma.chroma_gradients = true;
  chroma.lightness_weight = 0;
  const double c_lab =
      mean_cosine(classical_features(a, &region, lab), classical_features(b, &region, lab));
  const FeatureMap ca = classical_features(a, &region, chroma);
  const double c_chroma = mean_cosine(ca, classical_features(b, &region, chroma));
  std::printf("mean cosine of a cell with itself relit: CIE Lab %.3f, log-chromaticity %.3f\n",
              c_lab, c_chroma);
  EXPECT_EQ(ca.dim, 2 * 5 * (3 + 3 * 8));
  EXPECT_GT(c_chroma, 0.98);
  EXPECT_LT(1 - c_chroma, 0.5 * (1 - c_lab));  // less than half the dissimilarity
  ClassicalFeatureOptions both = chroma;
  both.background_delta_e = 3;  // its colour distances are CIE Lab's
  EXPECT_THROW(classical_features(a, &region, both), InvalidInput);
  both = chroma;
  both.lightness_weight = -1;
  EXPECT_THROW(classical_features(a, &region, both), InvalidInput);
}
