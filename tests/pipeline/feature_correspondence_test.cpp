// The classical feature correspondence on two renders of the built-in quadruped in slightly
// different poses, against the exact `ids` matches of the same pair: most visible vertices
// land within a few pixels. A random or a constant descriptor behind the same matcher fails
// the same bounds, so they measure the extractor, not the geometry.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <random>
#include <unordered_map>

#include "a3syn/core/errors.h"
#include "a3syn/corr/classical_features.h"
#include "a3syn/examples/example_quadruped.h"
#include "a3syn/examples/example_scene.h"
#include "a3syn/pipeline/feature_correspondence.h"
#include "a3syn/pipeline/view_render.h"
#include "a3syn/render/camera_ring.h"
#include "a3syn/render/mask.h"
#include "a3syn/rig/clip_sampling.h"
#include "a3syn/rig/posed_mesh.h"

using namespace a3syn;

namespace {

struct Pair {
  RiggedAsset rig = make_example_quadruped();
  TriangleMesh scene = make_example_scene("meadow");
  ProposalView view;
  ViewRender ours;
  Proposal other;
  Pair(double t0 = 0.0, double t1 = 0.12, int size = 256, const std::string& clip = "walk") {
    const TriangleMesh a = posed_mesh(rig, sample_clip(rig, clip, t0));
    const TriangleMesh b = posed_mesh(rig, sample_clip(rig, clip, t1));
    RingOptions ring;
    ring.width = ring.height = size;
    const BoundingSphere s = bounding_sphere(a.vertices);
    const Camera cam = orbit_camera(s, 35, 20, fitting_distance(s, ring), ring);
    ours = render_view(a, &scene, cam, 1);
    view = {cam, ours.layers.rgb,
            dilate_mask(ours.layers.object_mask, default_dilation_radius(size, size))};
    other = render_proposal(b, &scene, {view}, 0, 1);
  }
  CorrespondenceInput input(bool exact) const {
    CorrespondenceInput in;
    in.camera = &view.camera;
    in.render = &view.render;
    in.proposal = &other.images[0];
    in.render_pixels = &ours.pixels;
    in.render_visible = &ours.layers.vertex_visible;
    in.proposal_vertices = exact ? &other.vertices[0] : nullptr;
    in.region = &view.mask;
    return in;
  }
};

struct Errors {
  double median = 0;
  double within5 = 0;
  double moved = 0;  //!< median exact displacement between the two poses, pixels
  std::size_t count = 0;
};

//! Pixel errors of `found` against the exact matches, over the vertices both give.
Errors compare(const Pair& p, Correspondence& c) {
  IdsCorrespondence ids;
  std::unordered_map<int, Vec2> exact;
  std::vector<double> moved;
  for (const VertexMatch& m : ids.match(p.input(true))) {
    exact[m.vertex] = m.pixel;
    moved.push_back((m.pixel - p.ours.pixels[m.vertex]).norm());
  }
  std::vector<double> e;
  for (const VertexMatch& m : c.match(p.input(false))) {
    const auto it = exact.find(m.vertex);
    if (it != exact.end()) e.push_back((m.pixel - it->second).norm());
  }
  Errors r;
  r.count = e.size();
  if (e.empty()) return r;
  std::sort(e.begin(), e.end());
  std::sort(moved.begin(), moved.end());
  r.median = e[e.size() / 2];
  r.moved = moved[moved.size() / 2];
  r.within5 =
      static_cast<double>(std::count_if(e.begin(), e.end(), [](double x) { return x <= 5; })) /
      e.size();
  return r;
}

class RandomFeatures : public FeatureExtractor {
 public:
  std::string name() const override { return "random"; }
  FeatureMap extract(const Image& image, const Image*) override {
    FeatureMap m;
    m.width = image.width;
    m.height = image.height;
    m.dim = 16;
    std::normal_distribution<float> n;
    m.data.resize(m.cell_count() * m.dim);
    for (float& v : m.data) v = n(rng_);
    for (std::size_t c = 0; c < m.cell_count(); ++c) {
      float s = 0;
      for (int k = 0; k < m.dim; ++k) s += m.data[c * m.dim + k] * m.data[c * m.dim + k];
      for (int k = 0; k < m.dim; ++k) m.data[c * m.dim + k] /= std::sqrt(s);
    }
    return m;
  }

 private:
  std::mt19937 rng_{7};
};

class ConstantFeatures : public FeatureExtractor {
 public:
  std::string name() const override { return "constant"; }
  FeatureMap extract(const Image& image, const Image*) override {
    FeatureMap m;
    m.width = image.width;
    m.height = image.height;
    m.dim = 4;
    m.data.assign(m.cell_count() * m.dim, 0.5f);
    return m;
  }
};

}  // namespace

TEST(FeatureCorrespondence, ClassicalLandsNearTheExactMatches) {
  const Pair p;
  FeatureCorrespondence classical(std::make_unique<ClassicalFeatureExtractor>());
  EXPECT_EQ(classical.name(), "classical");
  const Errors e = compare(p, classical);
  std::printf(
      "classical: %zu vertices, median error %.2f px, %.1f%% within 5 px (poses differ by "
      "a median %.2f px)\n",
      e.count, e.median, 100 * e.within5, e.moved);
  ASSERT_GT(e.count, 300u);
  EXPECT_GT(e.moved, 1.5) << "the two poses must differ for the test to mean anything";
  EXPECT_LT(e.median, 3.0);
  EXPECT_GT(e.within5, 0.7);
}

TEST(FeatureCorrespondence, LargerPoseChangesMatchWorse) {
  // docs/features.md's limits: the graze clip from standing to the neck a third and all the
  // way (83 degrees) down, at 256 px.
  FeatureCorrespondence classical(std::make_unique<ClassicalFeatureExtractor>());
  const Errors small = compare(Pair(0.0, 0.35, 256, "graze"), classical);
  const Errors large = compare(Pair(0.0, 1.0, 256, "graze"), classical);
  for (const Errors* e : {&small, &large})
    std::printf(
        "graze: poses differ by a median %.2f px: median error %.2f px, %.1f%% within 5 px\n",
        e->moved, e->median, 100 * e->within5);
  EXPECT_GT(large.moved, small.moved);
  EXPECT_GT(small.within5, 0.7);
  EXPECT_LT(large.within5, small.within5);
}

TEST(FeatureCorrespondence, MutualNearestNeighboursKeepFewerButCloserMatches) {
  const Pair p;
  FeatureMatchOptions all;
  all.mutual = false;
  FeatureCorrespondence plain(std::make_unique<ClassicalFeatureExtractor>(), all);
  FeatureMatchOptions mo;
  mo.mutual = true;
  FeatureCorrespondence mutual(std::make_unique<ClassicalFeatureExtractor>(), mo);
  const Errors a = compare(p, plain), b = compare(p, mutual);
  std::printf("mutual: %zu of %zu kept, %.1f%% within 5 px (all: %.1f%%)\n", b.count, a.count,
              100 * b.within5, 100 * a.within5);
  EXPECT_LT(b.count, a.count);
  EXPECT_GT(b.count, a.count / 4);
  EXPECT_GE(b.within5, a.within5);
}

TEST(FeatureCorrespondence, RandomOrConstantDescriptorsFailTheSameBounds) {
  const Pair p;
  FeatureCorrespondence random(std::make_unique<RandomFeatures>());
  FeatureCorrespondence constant(std::make_unique<ConstantFeatures>());
  const Errors r = compare(p, random), c = compare(p, constant);
  std::printf("random: median %.1f px, %.1f%% within 5 px; constant: median %.1f px, %.1f%%\n",
              r.median, 100 * r.within5, c.median, 100 * c.within5);
  EXPECT_FALSE(r.median < 3.0 && r.within5 > 0.7);
  EXPECT_FALSE(c.median < 3.0 && c.within5 > 0.7);
}

TEST(FeatureCorrespondence, MatchesStayInsideTheObjectRegion) {
  const Pair p;
  FeatureCorrespondence classical(std::make_unique<ClassicalFeatureExtractor>());
  for (const VertexMatch& m : classical.match(p.input(false))) {
    const int x = std::clamp(static_cast<int>(m.pixel.x()), 0, p.view.mask.width - 1);
    const int y = std::clamp(static_cast<int>(m.pixel.y()), 0, p.view.mask.height - 1);
    // Soft-argmax averages cell centres inside the region; the carried sub-cell offset is
    // under a cell, so a match is at most a pixel or two off the region's edge.
    bool near = false;
    for (int dy = -2; dy <= 2 && !near; ++dy)
      for (int dx = -2; dx <= 2 && !near; ++dx) {
        const int u = std::clamp(x + dx, 0, p.view.mask.width - 1);
        const int v = std::clamp(y + dy, 0, p.view.mask.height - 1);
        near = p.view.mask.at(u, v) >= 128;
      }
    ASSERT_TRUE(near) << "vertex " << m.vertex << " matched outside the region";
  }
}

TEST(FeatureCorrespondence, NeedsTheImages) {
  const Pair p(0.0, 0.12, 64);
  FeatureCorrespondence classical(std::make_unique<ClassicalFeatureExtractor>());
  CorrespondenceInput in = p.input(false);
  in.proposal = nullptr;
  EXPECT_THROW(classical.match(in), InvalidInput);
  const Image small(32, 32, 3, 0);
  in = p.input(false);
  in.proposal = &small;
  EXPECT_THROW(classical.match(in), InvalidInput);
  EXPECT_THROW(FeatureCorrespondence(nullptr), InvalidInput);
}

// The kinematic repair reads each vertex's bone and the skeleton; without them the call is
// refused, and with no vertex on a bone it has nothing to repair: the matches are the plain ones.
TEST(FeatureCorrespondence, KinematicRepairNeedsTheBones) {
  const Pair p(0.0, 0.12, 64);
  FeatureMatchOptions o;
  o.kinematic_px = 8;
  FeatureCorrespondence repairing(std::make_unique<ClassicalFeatureExtractor>(), o);
  FeatureCorrespondence plain(std::make_unique<ClassicalFeatureExtractor>());
  CorrespondenceInput in = p.input(false);
  EXPECT_THROW(repairing.match(in), InvalidInput);
  const std::vector<int> no_bone(p.ours.pixels.size(), -1);
  const BoneJoints2D skeleton{{-1}, {Vec2(32, 32)}};
  in.vertex_bone = &no_bone;
  EXPECT_THROW(repairing.match(in), InvalidInput);  // still no skeleton
  in.skeleton = &skeleton;
  const std::vector<VertexMatch> a = repairing.match(in), b = plain.match(in);
  ASSERT_FALSE(a.empty());
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t k = 0; k < a.size(); ++k) EXPECT_EQ(a[k].pixel, b[k].pixel);
  const std::vector<int> short_list(3, -1);
  in.vertex_bone = &short_list;
  EXPECT_THROW(repairing.match(in), InvalidInput);
}

namespace {
//! Classical features that count how they are asked for them.
class CountingFeatures : public ClassicalFeatureExtractor {
 public:
  int batches = 0;
  std::size_t batch_images = 0;
  int extracted = 0;  //!< every image extracted, one by one or in a batch
  FeatureMap extract(const Image& image, const Image* mask) override {
    ++extracted;
    return ClassicalFeatureExtractor::extract(image, mask);
  }
  std::vector<FeatureMap> extract_batch(const std::vector<const Image*>& images,
                                        const std::vector<const Image*>& masks) override {
    ++batches;
    batch_images += images.size();
    return ClassicalFeatureExtractor::extract_batch(images, masks);
  }
};
}  // namespace

TEST(FeatureCorrespondence, SeveralViewsGoThroughOneBatchWithTheSameMatches) {
  const Pair a(0.0, 0.12, 128), b(0.0, 0.3, 128);
  auto counting = std::make_unique<CountingFeatures>();
  CountingFeatures* seen = counting.get();
  FeatureCorrespondence batched(std::move(counting));
  FeatureCorrespondence single(std::make_unique<ClassicalFeatureExtractor>());
  const std::vector<std::vector<VertexMatch>> m =
      batched.match_views({a.input(false), b.input(false)});
  EXPECT_EQ(seen->batches, 1);
  EXPECT_EQ(seen->batch_images, 4u);  // both renders and both proposals
  ASSERT_EQ(m.size(), 2u);
  const std::vector<VertexMatch> one[2] = {single.match(a.input(false)),
                                           single.match(b.input(false))};
  for (int k = 0; k < 2; ++k) {
    ASSERT_EQ(m[k].size(), one[k].size());
    ASSERT_FALSE(m[k].empty());
    for (std::size_t i = 0; i < m[k].size(); ++i) {
      EXPECT_EQ(m[k][i].vertex, one[k][i].vertex);
      EXPECT_EQ(m[k][i].pixel, one[k][i].pixel);
    }
  }
  CorrespondenceInput broken = a.input(false);
  broken.proposal = nullptr;
  EXPECT_THROW(batched.match_views({a.input(false), broken}), InvalidInput);
}

TEST(FeatureCorrespondence, RematchCallsSearchNearTheirSourcePixel) {
  // The graze clip all the way down moves the head far; a re-match call (the pose is the last
  // block's fit) with rematch_search_px 4 around the source pixel keeps every match within 4
  // px plus the soft-argmax window (2 cells of 2 px) and the carried offset of it; a first
  // call of the same matcher does not.
  const Pair p(0.0, 1.0, 256, "graze");
  FeatureMatchOptions o;
  o.rematch_search_px = 4;
  o.search_centre = SearchCentre::source;
  FeatureCorrespondence classical(std::make_unique<ClassicalFeatureExtractor>(), o);
  const double bound = 4 + 4 * std::sqrt(2.0) + 1.5;
  const auto farthest = [&](const std::vector<VertexMatch>& ms) {
    double d = 0;
    for (const VertexMatch& m : ms) d = std::max(d, (m.pixel - p.ours.pixels[m.vertex]).norm());
    return d;
  };
  const std::vector<VertexMatch> first = classical.match(p.input(false));
  CorrespondenceInput in = p.input(false);
  in.rematch = 1;
  const std::vector<VertexMatch> again = classical.match(in);
  std::printf("first call: %zu matches, farthest %.1f px; re-match: %zu, farthest %.1f px\n",
              first.size(), farthest(first), again.size(), farthest(again));
  ASSERT_FALSE(again.empty());
  EXPECT_GT(farthest(first), 2 * bound);
  EXPECT_LE(farthest(again), bound);
}

TEST(FeatureCorrespondence, LaterRematchesShrinkTheirSearchDownToTheMutualRadius) {
  // rematch_search_px 16 halved per re-match: the first searches 16 px, the third 4 px, the
  // fifth 1 px raised to the mutual radius (4 px): the bound of each is its radius plus the
  // soft-argmax window (2 cells of 2 px) and the carried offset.
  const Pair p(0.0, 1.0, 256, "graze");
  FeatureMatchOptions o;
  o.rematch_search_px = 16;
  o.rematch_shrink = 0.5;
  o.search_centre = SearchCentre::source;
  FeatureCorrespondence classical(std::make_unique<ClassicalFeatureExtractor>(), o);
  const auto bound = [](double radius) { return radius + 4 * std::sqrt(2.0) + 1.5; };
  const auto farthest = [&](int k) {
    CorrespondenceInput in = p.input(false);
    in.rematch = k;
    const std::vector<VertexMatch> ms = classical.match(in);
    EXPECT_FALSE(ms.empty());
    double d = 0;
    for (const VertexMatch& m : ms) d = std::max(d, (m.pixel - p.ours.pixels[m.vertex]).norm());
    return d;
  };
  const double d1 = farthest(1), d3 = farthest(3), d5 = farthest(5);
  std::printf("farthest match: re-match 1 %.1f px, 3 %.1f px, 5 %.1f px\n", d1, d3, d5);
  EXPECT_LE(d1, bound(16));
  EXPECT_GT(d1, bound(4));
  EXPECT_LE(d3, bound(4));
  EXPECT_LE(d5, bound(4));
}

TEST(FeatureCorrespondence, GuidedRematchCallsTakeTheRematchExtractor) {
  const Pair p(0.0, 0.12, 128);
  // Counters of the images each extractor is asked for (the correspondence owns them).
  const auto counting = [](CountingFeatures*& seen) {
    auto e = std::make_unique<CountingFeatures>();
    seen = e.get();
    return e;
  };
  CountingFeatures *first = nullptr, *fine = nullptr;
  FeatureMatchOptions o;
  o.rematch_search_px = 8;
  FeatureCorrespondence guided(counting(first), o, counting(fine));
  CorrespondenceInput in = p.input(false);
  EXPECT_FALSE(guided.match(in).empty());
  EXPECT_EQ(first->extracted, 2);  // our render and the proposal
  EXPECT_EQ(fine->extracted, 0);
  in.rematch = 1;
  EXPECT_FALSE(guided.match(in).empty());
  EXPECT_EQ(first->extracted, 2);
  EXPECT_EQ(fine->extracted, 2);
  EXPECT_EQ(guided.match_views({in, in}).size(), 2u);
  EXPECT_EQ(fine->extracted, 6);
  // A batch of a first call and a re-match: each view on its own extractor.
  EXPECT_EQ(guided.match_views({p.input(false), in}).size(), 2u);
  EXPECT_EQ(first->extracted, 4);
  EXPECT_EQ(fine->extracted, 8);
  // Without a guided re-match radius a re-match call is an ordinary one.
  CountingFeatures *plain_first = nullptr, *plain_fine = nullptr;
  FeatureCorrespondence unguided(counting(plain_first), {}, counting(plain_fine));
  EXPECT_FALSE(unguided.match(in).empty());
  EXPECT_EQ(plain_first->extracted, 2);
  EXPECT_EQ(plain_fine->extracted, 0);
}
