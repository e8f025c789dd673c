// Every gradient of the fit against central finite differences (double precision).
#include <gtest/gtest.h>

#include "a3syn/bench/synthetic_targets.h"
#include "a3syn/core/random_vec.h"
#include "a3syn/optim/adam.h"
#include "a3syn/optim/losses.h"
#include "a3syn/optim/objective.h"
#include "a3syn/rig/lbs.h"
#include "a3syn/rig/rotation_gradient.h"
#include "test_rig.h"

namespace a3syn {
namespace {

using test::central_differences;
using test::relative_error;

constexpr double kTol = 1e-5;

TEST(RotationGradient, MatchesFiniteDifferences) {
  std::mt19937 rng(1);
  std::uniform_real_distribution<double> u(-2.0, 2.0);
  for (const Vec3& a :
       {random_vec3(u, rng), Vec3(0.3, -0.1, 0.2), Vec3(1e-9, 0, 2e-9), Vec3::Zero().eval()}) {
    Mat3 G;
    G.setRandom();
    const VecX x = a;
    const VecX fd = central_differences(
        [&](const VecX& y) { return G.cwiseProduct(rotation_from_axis_angle(y)).sum(); }, x, 1e-6);
    const VecX g = rotation_vjp(a, G);
    EXPECT_LT(relative_error(g, fd), kTol) << "a = " << a.transpose();
  }
}

TEST(Chain, ForwardMatchesRigSkinning) {
  const RiggedAsset asset = test::make_test_creature();
  const RigState rest = rest_state(asset);
  const Articulation model(asset, rest);
  std::mt19937 rng(2);
  const FitParameters p = test::random_parameters(model.bone_count(), rng);
  ChainState st;
  chain_forward_matrices(model, p, st);
  chain_forward_vertices(model, st);
  Pose pose;
  pose.rotations.assign(asset.nodes.size(), Vec3::Zero());
  for (int b = 0; b < model.bone_count(); ++b) pose.rotations[model.bone_node()[b]] = p.A[b];
  pose.global = p.T;
  const auto ref = skin_asset(asset, model.skinning(), topological_order(asset), rest, pose);
  ASSERT_EQ(ref.size(), st.y.size());
  double err = 0.0;
  for (std::size_t v = 0; v < ref.size(); ++v) err = std::max(err, (ref[v] - st.y[v]).norm());
  EXPECT_LT(err, 1e-12);
  EXPECT_GT(model.vertex_count(), 100u);
}

TEST(Chain, LbsGradientWrtAllParameters) {
  const RiggedAsset asset = test::make_test_creature();
  const Articulation model(asset, rest_state(asset));
  std::mt19937 rng(3);
  const FitParameters p = test::random_parameters(model.bone_count(), rng);
  // f = sum_v <c_v, y_v> over a subset of vertices.
  std::vector<int> verts;
  std::vector<Vec3> c;
  for (std::size_t v = 0; v < model.vertex_count(); v += 3) {
    verts.push_back(static_cast<int>(v));
    c.push_back(Vec3::Random());
  }
  auto f = [&](const VecX& x) {
    ChainState st;
    chain_forward_matrices(model, unpack(x, model.bone_count()), st);
    double s = 0;
    for (std::size_t i = 0; i < verts.size(); ++i) s += c[i].dot(posed_vertex(model, st, verts[i]));
    return s;
  };
  const VecX x = pack(p);
  ChainState st;
  chain_forward_matrices(model, p, st);
  std::vector<Mat34> slot_bar(st.slot.size(), Mat34::Zero());
  lbs_vjp(model, verts, c, slot_bar);
  VecX g = VecX::Zero(x.size());
  slot_vjp(model, p, st, slot_bar, g);
  const VecX fd = central_differences(f, x);
  EXPECT_LT(relative_error(g, fd), kTol);
  // Every group gets gradient (A, translation, rotation, scale).
  EXPECT_GT(g.head(3 * model.bone_count()).norm(), 0);
  EXPECT_GT(g.tail(7).norm(), 0);
}

TEST(Chain, BoneTipsAreNotMovedByTheirOwnRotationAlone) {
  // A sanity check of the articulation convention: rotating a joint moves its children, not
  // its own joint position.
  const RiggedAsset asset = test::make_test_creature(false);
  const Articulation model(asset, rest_state(asset));
  FitParameters p = rest_parameters(model.bone_count(), Similarity{});
  ChainState st0, st1;
  chain_forward_matrices(model, p, st0);
  p.A[1] = Vec3(0.4, 0.2, 0.1);  // spine
  chain_forward_matrices(model, p, st1);
  const auto a = bone_positions(model, st0), b = bone_positions(model, st1);
  EXPECT_LT((a[1] - b[1]).norm(), 1e-12);
  EXPECT_GT((a[2] - b[2]).norm(), 1e-3);  // neck moves
}

TEST(Projection, JacobianMatchesFiniteDifferencesAndCameraModule) {
  const Camera cam = orbit_camera(Vec3(0.1, 0.9, 0.2), 4.0, 30, 20);
  const Vec3 x(0.3, 1.1, -0.2);
  Eigen::Matrix<double, 2, 3> J;
  const Vec2 u = project_point(cam, x, &J);
  EXPECT_LT((u - project(cam, x)).norm(), 1e-12);
  EXPECT_LT((J - project_jacobian(cam, x)).norm(), 1e-12);
  for (int r = 0; r < 2; ++r) {
    const VecX fd =
        central_differences([&](const VecX& y) { return project(cam, Vec3(y))[r]; }, VecX(x), 1e-6);
    EXPECT_LT(relative_error(J.row(r).transpose(), fd), kTol);
  }
}

struct LossFixture : ::testing::Test {
  RiggedAsset asset = test::make_test_creature();
  Articulation model{asset, rest_state(asset)};
  std::vector<FitView> views;
  FitParameters p;
  void SetUp() override {
    std::mt19937 rng(4);
    p = test::random_parameters(model.bone_count(), rng, 0.3);
    p.T.translation = Vec3(0.05, -0.02, 0.03);
    const FitParameters target = test::random_parameters(model.bone_count(), rng, 0.5);
    ChainState st;
    chain_forward_matrices(model, target, st);
    chain_forward_vertices(model, st);
    const auto& tris = model.skinning().triangles;
    for (double az : {20.0, 140.0}) {
      FitView v;
      v.camera = orbit_camera(Vec3(0, 1, 0.3), 4.0, az, 25);
      const auto vis = visible_vertices(v.camera, st.y, tris);
      v.clusters = bone_correspondence(model.vertex_bone(), model.bone_count(),
                                       exact_matches(v.camera, st.y, vis))
                       .clusters;
      views.push_back(v);
    }
  }
};

TEST_F(LossFixture, BoneCorrespondenceLoss) {
  auto f = [&](const VecX& x) {
    ChainState st;
    chain_forward_matrices(model, unpack(x, model.bone_count()), st);
    return bc_loss(model, st, views[0], 1.0, nullptr);
  };
  const VecX x = pack(p);
  ChainState st;
  chain_forward_matrices(model, p, st);
  std::vector<Mat34> sb(st.slot.size(), Mat34::Zero());
  const double L = bc_loss(model, st, views[0], 1.0, &sb);
  EXPECT_GT(L, 1.0);
  VecX g = VecX::Zero(x.size());
  slot_vjp(model, p, st, sb, g);
  EXPECT_LT(relative_error(g, central_differences(f, x)), kTol);
}

// The fit's own objective, one term at a time: L_BC of each view alone (lambda_RP = 0, no
// scene), then L_MVBC over both, against central differences of evaluate().
TEST_F(LossFixture, ProductionBcTermPerViewAndMultiView) {
  LossOptions lo;
  lo.lambda_rp = 0.0;
  FitObjective obj(model, views, nullptr, lo);
  const VecX x = pack(p);
  for (int active = 0; active <= 2; ++active) {
    std::vector<bool> mask(views.size(), active == 2);
    if (active < 2) mask[active] = true;
    obj.set_active_views(mask);
    VecX g;
    const LossTerms t = obj.evaluate(x, &g);
    EXPECT_GT(t.bc, 1.0);
    const VecX fd =
        central_differences([&](const VecX& y) { return obj.evaluate(y, nullptr).total; }, x);
    EXPECT_LT(relative_error(g, fd), kTol) << "views mask " << active;
    if (active < 2) {
      ChainState st;
      chain_forward_matrices(model, p, st);
      EXPECT_NEAR(t.bc, bc_loss(model, st, views[active], 1.0, nullptr), 1e-9 * t.bc);
    }
  }
}

TEST_F(LossFixture, RotationPenalty) {
  const VecX x = pack(p);
  VecX g = VecX::Zero(x.size());
  const double L = rp_loss(model, p, 1.2, 1.0, &g);
  EXPECT_GT(L, 0.0);
  const VecX fd = central_differences(
      [&](const VecX& y) {
        return rp_loss(model, unpack(y, model.bone_count()), 1.2, 1.0, nullptr);
      },
      x);
  EXPECT_LT(relative_error(g, fd), kTol);
  // alpha^level: the same rotation costs more on a deeper bone (head level 3 vs root 0).
  FitParameters q = rest_parameters(model.bone_count(), Similarity{});
  q.A[0] = Vec3(0.1, 0, 0);
  const double root = rp_loss(model, q, 1.2, 1.0, nullptr);
  q.A[0].setZero();
  q.A[3] = Vec3(0.1, 0, 0);
  EXPECT_NEAR(rp_loss(model, q, 1.2, 1.0, nullptr) / root, std::pow(1.2, model.bone_level()[3]),
              1e-12);
  EXPECT_EQ(model.bone_level()[0], 0);
  EXPECT_EQ(model.bone_level()[3], 3);
}

double sdf_value(const Articulation& model, const SdfField& sdf, const VecX& x,
                 SdfLossValue* info = nullptr) {
  ChainState st;
  chain_forward_matrices(model, unpack(x, model.bone_count()), st);
  chain_forward_vertices(model, st);
  std::vector<double> psi;
  const SdfLossValue s = sdf_loss(model, st, sdf, {}, psi, nullptr);
  if (info) *info = s;
  return s.weighted;
}

void check_sdf_gradient(const Articulation& model, const SdfField& sdf, const FitParameters& p,
                        bool expect_pull) {
  const VecX x = pack(p);
  SdfLossValue info;
  sdf_value(model, sdf, x, &info);
  EXPECT_EQ(info.pulling, expect_pull);
  ChainState st;
  chain_forward_matrices(model, p, st);
  chain_forward_vertices(model, st);
  std::vector<Mat34> sb(st.slot.size(), Mat34::Zero());
  std::vector<double> psi;
  sdf_loss(model, st, sdf, {}, psi, &sb);
  VecX g = VecX::Zero(x.size());
  slot_vjp(model, p, st, sb, g);
  const VecX fd =
      central_differences([&](const VecX& y) { return sdf_value(model, sdf, y); }, x, 1e-7);
  EXPECT_LT(relative_error(g, fd), kTol);
  EXPECT_GT(g.norm(), 0.0);
}

TEST_F(LossFixture, SdfPullToContactWithAPlane) {
  // Floor well below the creature: every psi > 0, min term active.
  const PlaneSdf floor(Vec3(0.1, 1, 0.05), -1.0);
  check_sdf_gradient(model, floor, p, true);
}

TEST_F(LossFixture, SdfPushOutOfAPlaneAndASphere) {
  const PlaneSdf floor(Vec3(0.1, 1, 0.05), 0.9);  // cuts through the legs
  check_sdf_gradient(model, floor, p, false);
  const FunctionSdf ball([](const Vec3& x, Vec3* g) {
    const Vec3 c(0.1, 1.0, 0.5);
    if (g) *g = (x - c).normalized();
    return (x - c).norm() - 0.3;
  });
  check_sdf_gradient(model, ball, p, false);
}

TEST(GridSdf, InterpolatesAndDifferentiatesInsideCells) {
  const FunctionSdf ball([](const Vec3& x, Vec3* g) {
    if (g) *g = x.normalized();
    return x.norm() - 0.5;
  });
  const GridSdf grid(ball, Vec3::Constant(-1), Vec3::Constant(1), 64);
  Vec3 g;
  // Grid nodes reproduce the samples.
  const Vec3 node = Vec3::Constant(-1) + Vec3(10, 20, 30) * (2.0 / 63);
  EXPECT_NEAR(grid.value_and_gradient(node, g), ball.value_and_gradient(node, g), 1e-12);
  // Near the surface the interpolant is close to the true distance.
  const Vec3 x(0.31, 0.22, -0.27);
  Vec3 gt;
  EXPECT_NEAR(grid.value_and_gradient(x, g), ball.value_and_gradient(x, gt), 1e-3);
  EXPECT_LT((g - gt).norm(), 0.05);
  const VecX fd = central_differences(
      [&](const VecX& y) {
        Vec3 d;
        return grid.value_and_gradient(Vec3(y), d);
      },
      VecX(x), 1e-7);
  EXPECT_LT(relative_error(g, fd), kTol);
  // Outside the box the value keeps growing.
  EXPECT_GT(grid.value_and_gradient(Vec3(2, 0, 0), g),
            grid.value_and_gradient(Vec3(1, 0, 0), gt) + 0.9);
  std::vector<Vec3> pts = {x, node};
  std::vector<double> vals(2);
  grid.values(pts, vals);
  EXPECT_NEAR(vals[0], grid.value_and_gradient(x, g), 1e-15);
}

TEST_F(LossFixture, WholeStepMultiViewWithSdf) {
  const PlaneSdf floor(Vec3(0.1, 1, 0.05), 0.9);
  for (const SdfField* sdf :
       {static_cast<const SdfField*>(&floor), static_cast<const SdfField*>(nullptr)}) {
    FitObjective obj(model, views, sdf);
    const VecX x = pack(p);
    VecX g;
    const LossTerms t = obj.evaluate(x, &g);
    EXPECT_GT(t.bc, 0.0);
    EXPECT_GT(t.rp, 0.0);
    EXPECT_NEAR(t.total, t.bc + 100 * t.rp + (sdf ? 1000 * t.sdf : 0.0), 1e-9 * t.total);
    const VecX fd =
        central_differences([&](const VecX& y) { return obj.evaluate(y, nullptr).total; }, x);
    EXPECT_LT(relative_error(g, fd), kTol);
    // The multi-view term is the mean of the per-view terms.
    const auto per_view = obj.view_losses(x);
    EXPECT_NEAR(t.bc, 0.5 * (per_view[0] + per_view[1]), 1e-9 * t.bc);
  }
}

}  // namespace
}  // namespace a3syn

namespace a3syn {
namespace {

TEST_F(LossFixture, SdfCullingGivesTheSameLossAndGradient) {
  // A grid floor just under the lowest vertex (pull to contact) or through the legs (push
  // out); the culled and the plain objective walk the same Adam path.
  ChainState st;
  chain_forward_matrices(model, p, st);
  chain_forward_vertices(model, st);
  double low = 1e9;
  for (const Vec3& y : st.y) low = std::min(low, y.y());
  for (double offset : {low - 0.02, low + 0.05}) {
    const PlaneSdf plane(Vec3::UnitY(), offset);
    const GridSdf grid(plane, Vec3(-2, -1, -2), Vec3(2, 3, 2), 32);
    EXPECT_GE(grid.lipschitz(), 1.0);
    EXPECT_LT(grid.lipschitz(), 2.0 + 1e-9);
    FitObjective culled(model, views, &grid), plain(model, views, &grid);
    plain.set_sdf_culling(false);
    LearningRates small;
    small.articulation = small.translation = small.rotation = 1e-3;
    Adam adam(packed_size(model.bone_count()), parameter_groups(model.bone_count(), small));
    VecX x = pack(p), g1, g2;
    std::size_t lookups = 0, total = 0;
    for (int step = 0; step < 60; ++step) {
      const LossTerms a = culled.evaluate(x, &g1);
      const LossTerms b = plain.evaluate(x, &g2);
      ASSERT_NEAR(a.sdf, b.sdf, 1e-12 * std::max(1.0, std::abs(b.sdf)))
          << "step " << step;  // posed in a different summation order
      ASSERT_EQ(a.sdf_pulling, b.sdf_pulling);
      ASSERT_LT((g1 - g2).norm(), 1e-12 * std::max(1.0, g2.norm())) << "step " << step;
      lookups += culled.sdf_lookups();
      total += plain.sdf_lookups();
      adam.step(x, g1);
    }
    EXPECT_LT(lookups, total / 2) << "offset " << offset;  // most vertices were skipped
  }
}

}  // namespace
}  // namespace a3syn
