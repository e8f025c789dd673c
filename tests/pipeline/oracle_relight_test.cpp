// The relit oracle (`a3syn bench cases --relight`): each proposal view shaded under its own
// light, background and object tint. The images change, the geometry does not: the object's
// masks, vertex pixels and visibility are those of the plain render, and the draws repeat
// for the same seed.
#include <gtest/gtest.h>

#include <cmath>

#include "a3syn/core/errors.h"
#include "a3syn/examples/example_quadruped.h"
#include "a3syn/examples/example_scene.h"
#include "a3syn/pipeline/oracle_source.h"
#include "a3syn/pipeline/view_render.h"
#include "a3syn/render/camera_ring.h"
#include "a3syn/render/mask.h"
#include "a3syn/rig/clip_sampling.h"
#include "a3syn/rig/posed_mesh.h"

using namespace a3syn;

namespace {

// Fraction of pixels whose colour differs by more than 8 levels in some channel.
double changed_fraction(const Image& a, const Image& b) {
  EXPECT_EQ(a.data.size(), b.data.size());
  int changed = 0;
  for (int y = 0; y < a.height; ++y)
    for (int x = 0; x < a.width; ++x) {
      bool c = false;
      for (int k = 0; k < 3; ++k) c = c || std::abs(int(a.at(x, y, k)) - int(b.at(x, y, k))) > 8;
      changed += c;
    }
  return static_cast<double>(changed) / (a.width * a.height);
}

struct Fixture {
  RiggedAsset rig = make_example_quadruped();
  TriangleMesh scene = make_example_scene("meadow");
  CaseTarget target{"walk", 0.3, Similarity{}};
  std::vector<ProposalView> views;
  Fixture() {
    const TriangleMesh rest = posed_mesh(rig, rest_state(rig));
    RingOptions ring;
    ring.width = ring.height = 128;
    const BoundingSphere s = bounding_sphere(rest.vertices);
    for (double az : {20.0, 110.0}) {
      const Camera cam = orbit_camera(s, az, 20, fitting_distance(s, ring), ring);
      const ViewRender r = render_view(rest, &scene, cam, 1);
      views.push_back({cam, r.layers.rgb, dilate_mask(r.layers.object_mask, 6)});
    }
  }
  ProposalRequest request(int round = 1) const {
    ProposalRequest r;
    r.stage = 2;
    r.round = round;
    r.views = views;
    r.seeds = {7};
    return r;
  }
};

}  // namespace

TEST(OracleRelight, ShadingChangesWithTheSeedAndRepeatsForTheSame) {
  const RelightOptions o;
  const ShadeOptions a = relit_shading({}, o, 1), again = relit_shading({}, o, 1);
  const ShadeOptions b = relit_shading({}, o, 2);
  EXPECT_EQ(a.light_direction, again.light_direction);
  EXPECT_EQ(a.background, again.background);
  ASSERT_EQ(a.mesh_tint.size(), 1u);
  EXPECT_EQ(a.mesh_tint[0], again.mesh_tint[0]);
  EXPECT_NE(a.light_direction, b.light_direction);
  EXPECT_NE(a.mesh_tint[0], b.mesh_tint[0]);
  // Every draw within the documented ranges.
  const ShadeOptions base;
  for (std::uint64_t seed = 0; seed < 200; ++seed) {
    const ShadeOptions s = relit_shading(base, o, mix_seed(seed, {1, 2}));
    const double el = std::asin(s.light_direction.normalized().y()) * 180 / 3.14159265358979;
    EXPECT_GE(el, o.elevation_min_deg - 1e-9);
    EXPECT_LE(el, o.elevation_max_deg + 1e-9);
    EXPECT_GE(s.diffuse, base.diffuse * (1 - o.diffuse_spread));
    EXPECT_LE(s.diffuse, base.diffuse * (1 + o.diffuse_spread));
    EXPECT_GE(s.ambient, base.ambient * (1 - o.ambient_spread));
    EXPECT_LE(s.ambient, base.ambient * (1 + o.ambient_spread));
    for (int c = 0; c < 3; ++c) {
      EXPECT_GE(s.mesh_tint[0][c], 1 - o.tint_spread);
      EXPECT_LE(s.mesh_tint[0][c], 1 + o.tint_spread);
    }
  }
  RelightOptions bad;
  bad.tint_spread = 1.5;
  EXPECT_THROW(relit_shading({}, bad, 0), InvalidInput);
  bad = {};
  bad.elevation_min_deg = 80;
  EXPECT_THROW(relit_shading({}, bad, 0), InvalidInput);
}

TEST(OracleRelight, RelitViewKeepsTheSilhouetteAndVertexPixels) {
  Fixture f;
  const TriangleMesh posed = posed_mesh(f.rig, sample_clip(f.rig, "walk", 0.3));
  const Camera& cam = f.views[0].camera;
  const ViewRender plain = render_view(posed, &f.scene, cam, 2);
  const ViewRender relit = render_view(posed, &f.scene, cam, 2, relit_shading({}, {}, 3));
  EXPECT_EQ(relit.layers.object_mask.data, plain.layers.object_mask.data);
  EXPECT_EQ(relit.layers.visible_mask.data, plain.layers.visible_mask.data);
  EXPECT_EQ(relit.layers.vertex_visible, plain.layers.vertex_visible);
  EXPECT_EQ(relit.pixels, plain.pixels);
  EXPECT_GT(plain.layers.visible_pixels, 200);
  // The object's pixels changed (light and tint), and the sky's (background).
  int object = 0, object_changed = 0;
  for (int y = 0; y < cam.height; ++y)
    for (int x = 0; x < cam.width; ++x) {
      if (!plain.layers.visible_mask.at(x, y, 0)) continue;
      ++object;
      int d = 0;
      for (int k = 0; k < 3; ++k)
        d = std::max(
            d, std::abs(int(plain.layers.rgb.at(x, y, k)) - int(relit.layers.rgb.at(x, y, k))));
      object_changed += d > 8;
    }
  EXPECT_GT(object_changed, object / 2);
}

TEST(OracleRelight, ProposalsDifferFromThePlainOracleButNotInGeometry) {
  Fixture f;
  OracleProposalSource plain(f.rig, f.scene, f.target, 1);
  OracleProposalSource relit(f.rig, f.scene, f.target, 1, OracleRelight{{}, 42});
  OracleProposalSource same(f.rig, f.scene, f.target, 1, OracleRelight{{}, 42});
  OracleProposalSource other(f.rig, f.scene, f.target, 1, OracleRelight{{}, 43});
  const Proposal p = plain.propose(f.request()).at(0);
  const Proposal r = relit.propose(f.request()).at(0);
  const Proposal s = same.propose(f.request()).at(0);
  const Proposal o = other.propose(f.request()).at(0);
  const Proposal next_round = relit.propose(f.request(2)).at(0);
  ASSERT_EQ(r.images.size(), 2u);
  for (std::size_t k = 0; k < r.images.size(); ++k) {
    EXPECT_GT(changed_fraction(p.images[k], r.images[k]), 0.1) << k;
    EXPECT_EQ(r.images[k].data, s.images[k].data) << k;  // deterministic per seed
    EXPECT_GT(changed_fraction(r.images[k], o.images[k]), 0.01) << k;
    EXPECT_GT(changed_fraction(r.images[k], next_round.images[k]), 0.01) << k;
    EXPECT_EQ(r.vertices[k].pixel, p.vertices[k].pixel) << k;
    EXPECT_EQ(r.vertices[k].visible, p.vertices[k].visible) << k;
  }
  EXPECT_TRUE(r.info.contains("relight_seed"));
  EXPECT_FALSE(p.info.contains("relight_seed"));
}
