// The built-in example rig and scene kit: structure, closed outward-facing meshes, and clips
// that do what their names say (checked through the rig module, not against stored numbers).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <iostream>
#include <map>
#include <numbers>
#include <set>

#include "a3syn/core/bounding_box.h"
#include "a3syn/core/errors.h"
#include "a3syn/examples/example_quadruped.h"
#include "a3syn/examples/example_scene.h"
#include "a3syn/rig/clip_sampling.h"
#include "a3syn/rig/forward_kinematics.h"
#include "a3syn/rig/lbs.h"
#include "a3syn/rig/rig_checks.h"

namespace a3syn {
namespace {

double signed_volume(const std::vector<Vec3>& v, const std::vector<Vec3i>& tris) {
  double vol = 0;
  for (const Vec3i& t : tris) vol += v[t[0]].dot(v[t[1]].cross(v[t[2]])) / 6.0;
  return vol;
}

//! Every directed edge must meet its opposite exactly once: closed and consistently oriented.
//! With weld, vertices are merged by exact position first (colour seams duplicate vertices).
std::size_t unmatched_edges(const std::vector<Vec3>& v, const std::vector<Vec3i>& tris,
                            bool weld = false) {
  std::map<std::tuple<double, double, double>, int> welded;
  std::vector<int> id(v.size());
  for (std::size_t i = 0; i < v.size(); ++i)
    id[i] =
        weld ? welded.try_emplace({v[i].x(), v[i].y(), v[i].z()}, static_cast<int>(welded.size()))
                   .first->second
             : static_cast<int>(i);
  std::map<std::pair<int, int>, int> edges;
  for (const Vec3i& t : tris)
    for (int k = 0; k < 3; ++k) ++edges[{id[t[k]], id[t[(k + 1) % 3]]}];
  std::size_t bad = 0;
  for (const auto& [e, count] : edges) {
    auto it = edges.find({e.second, e.first});
    if (count != 1 || it == edges.end() || it->second != 1) ++bad;
  }
  return bad;
}

double min_triangle_area(const std::vector<Vec3>& v, const std::vector<Vec3i>& tris) {
  double m = INFINITY;
  for (const Vec3i& t : tris)
    m = std::min(m, 0.5 * (v[t[1]] - v[t[0]]).cross(v[t[2]] - v[t[0]]).norm());
  return m;
}

struct Posed {
  std::vector<Vec3> vertices;
  std::vector<Mat4> world;
};

Posed pose_at(const RiggedAsset& a, const SkinningData& d, const std::string& clip, double t) {
  const auto order = topological_order(a);
  const RigState state = clip.empty() ? rest_state(a) : sample_clip(a, clip, t);
  return {skin_asset(a, d, order, state, {}), forward_kinematics(a, order, state, {})};
}

int joint_node(const RiggedAsset& a, const std::string& name) {
  for (std::size_t i = 0; i < a.nodes.size(); ++i)
    if (a.nodes[i].name == name) return static_cast<int>(i);
  ADD_FAILURE() << "no node " << name;
  return 0;
}

Vec3 position(const Posed& p, int node) { return p.world[node].topRightCorner<3, 1>(); }

double min_y(const std::vector<Vec3>& v) {
  double m = INFINITY;
  for (const Vec3& p : v) m = std::min(m, p.y());
  return m;
}

//! Global vertices whose largest weight is on one of these joints.
std::vector<std::size_t> vertices_of(const RiggedAsset& a, const SkinningData& d,
                                     const std::set<std::string>& joints) {
  std::vector<std::size_t> out;
  for (std::size_t v = 0; v < d.vertex_count(); ++v) {
    int best = 0;
    for (int k = 1; k < d.influences; ++k)
      if (d.weight[v * d.influences + k] > d.weight[v * d.influences + best]) best = k;
    const int s = d.slot[v * d.influences + best];
    if (s >= 0 && joints.count(a.nodes[d.slot_node[s]].name)) out.push_back(v);
  }
  return out;
}

const char* kFeet[4] = {"hind_foot_L", "hind_foot_R", "front_foot_L", "front_foot_R"};

class Quadruped : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    asset_ = new RiggedAsset(make_example_quadruped());
    data_ = new SkinningData(prepare_skinning(*asset_));
  }
  static void TearDownTestSuite() {
    delete asset_;
    delete data_;
  }
  static RiggedAsset* asset_;
  static SkinningData* data_;
};
RiggedAsset* Quadruped::asset_ = nullptr;
SkinningData* Quadruped::data_ = nullptr;

TEST_F(Quadruped, HasAboutTwentyJointsInOneTree) {
  const RiggedAsset& a = *asset_;
  ASSERT_EQ(a.skins.size(), 1u);
  const Skin& skin = a.skins[0];
  std::cout << "quadruped: " << skin.joints.size() << " joints, " << data_->vertex_count()
            << " vertices, " << data_->triangles.size() << " triangles, " << a.clips.size()
            << " clips\n";
  EXPECT_GE(skin.joints.size(), 18u);
  EXPECT_LE(skin.joints.size(), 24u);
  std::set<std::string> names;
  int roots = 0;
  for (int j : skin.joints) {
    names.insert(a.nodes[j].name);
    const int p = a.nodes[j].parent;
    if (p < 0) {
      ++roots;
    } else {
      EXPECT_NE(std::find(skin.joints.begin(), skin.joints.end(), p), skin.joints.end())
          << a.nodes[j].name;
    }
  }
  EXPECT_EQ(names.size(), skin.joints.size()) << "joint names are unique";
  EXPECT_EQ(roots, 1);
  for (const char* n : {"hips", "spine1", "spine2", "spine3", "neck", "head", "tail1", "tail2",
                        "tail3", "hind_upper_L", "hind_lower_L", "hind_foot_L", "front_upper_R",
                        "front_lower_R", "front_foot_R"})
    EXPECT_TRUE(names.count(n)) << n;
  // Inverse binds are the inverses of the rest world matrices.
  const Posed rest = pose_at(a, *data_, "", 0);
  for (std::size_t j = 0; j < skin.joints.size(); ++j)
    EXPECT_TRUE((rest.world[skin.joints[j]] * skin.inverse_bind[j]).isIdentity(1e-12)) << j;
  // Rest rotations are not all identity: a fixture that exercises rotations "after the rest
  // rotation".
  int rotated = 0;
  for (int j : skin.joints) rotated += a.nodes[j].rotation.angularDistance(Quat::Identity()) > 0.1;
  EXPECT_GT(rotated, 10);
}

TEST_F(Quadruped, WeightsAreSmoothAndNormalised) {
  int multi = 0, rows = 0;
  for (const Primitive& p : asset_->meshes[0].primitives) {
    ASSERT_LE(p.influences_per_vertex, 4);
    ASSERT_EQ(p.normals.size(), p.positions.size());
    for (std::size_t v = 0; v < p.positions.size(); ++v) {
      double sum = 0;
      int nonzero = 0;
      for (int k = 0; k < p.influences_per_vertex; ++k) {
        const float w = p.weights[v * p.influences_per_vertex + k];
        EXPECT_GE(w, 0.0f);
        sum += w;
        nonzero += w > 0.05f;
      }
      EXPECT_NEAR(sum, 1.0, 1e-6);
      EXPECT_NEAR(p.normals[v].norm(), 1.0, 1e-9);
      multi += nonzero > 1;
      ++rows;
    }
  }
  // Smooth weights: a good share of vertices blend two or more bones noticeably.
  EXPECT_GT(multi, rows / 5) << multi << " of " << rows;
}

TEST_F(Quadruped, PassesRigChecks) {
  const auto results = check_rig(*asset_);
  for (const auto& r : results) {
    std::cout << "  " << to_string(r.status) << " " << r.name << ": " << r.message << "\n";
    EXPECT_EQ(r.status, CheckStatus::Pass) << r.name << ": " << r.message;
  }
  EXPECT_FALSE(any_failed(results));
}

TEST_F(Quadruped, ClosedOutwardMeshWithThreeColours) {
  const RiggedAsset& a = *asset_;
  ASSERT_EQ(a.meshes[0].primitives.size(), 3u);
  std::set<std::tuple<double, double, double>> colours;
  for (const Material& m : a.materials)
    colours.insert({m.base_color_factor[0], m.base_color_factor[1], m.base_color_factor[2]});
  EXPECT_EQ(colours.size(), 3u);
  for (const Primitive& p : a.meshes[0].primitives) EXPECT_FALSE(p.triangles.empty());
  const Posed rest = pose_at(a, *data_, "", 0);
  EXPECT_EQ(unmatched_edges(rest.vertices, data_->triangles, true), 0u);
  EXPECT_GT(min_triangle_area(rest.vertices, data_->triangles), 1e-9);
  const double vol = signed_volume(rest.vertices, data_->triangles);
  std::cout << "quadruped signed volume " << vol << " m^3\n";
  EXPECT_GT(vol, 0.0);
  // Stored normals agree with the outward triangle normals.
  int agree = 0, total = 0;
  for (const Primitive& p : a.meshes[0].primitives)
    for (const Vec3i& t : p.triangles) {
      const Vec3 n =
          (p.positions[t[1]] - p.positions[t[0]]).cross(p.positions[t[2]] - p.positions[t[0]]);
      for (int k = 0; k < 3; ++k) agree += n.dot(p.normals[t[k]]) > 0;
      total += 3;
    }
  EXPECT_GT(agree, 0.99 * total);
}

TEST(QuadrupedSize, NoseToTailBaseIsBodyLengthFeetOnGroundFacingPlusZ) {
  for (double L : {1.0, 0.4, 2.5}) {
    QuadrupedOptions o;
    o.body_length = L;
    o.ring_segments = 8;
    const RiggedAsset a = make_example_quadruped(o);
    EXPECT_FALSE(any_failed(check_rig(a))) << L;
    const SkinningData d = prepare_skinning(a);
    const Posed rest = pose_at(a, d, "", 0);
    double max_z = -INFINITY;
    for (const Vec3& p : rest.vertices) max_z = std::max(max_z, p.z());
    EXPECT_NEAR(max_z - position(rest, joint_node(a, "tail1")).z(), L, 1e-9 * L);
    EXPECT_NEAR(min_y(rest.vertices), 0.0, 1e-9 * L);
    EXPECT_GT(position(rest, joint_node(a, "head")).z(),
              position(rest, joint_node(a, "hips")).z() + 0.3 * L);
    // The lowest points belong to the feet.
    const auto feet = vertices_of(a, d, {kFeet[0], kFeet[1], kFeet[2], kFeet[3]});
    double feet_min = INFINITY, other_min = INFINITY;
    std::set<std::size_t> fs(feet.begin(), feet.end());
    for (std::size_t v = 0; v < rest.vertices.size(); ++v) {
      double& m = fs.count(v) ? feet_min : other_min;
      m = std::min(m, rest.vertices[v].y());
    }
    EXPECT_NEAR(feet_min, 0.0, 1e-9 * L);
    EXPECT_GT(other_min, 0.03 * L);
  }
  EXPECT_THROW(make_example_quadruped({-1.0, 12}), InvalidInput);
}

TEST_F(Quadruped, HasTheFourClips) {
  for (const char* name : {"walk", "graze", "sit", "jump"}) {
    const int c = asset_->find_clip(name);
    ASSERT_GE(c, 0) << name;
    const Clip& clip = asset_->clips[c];
    EXPECT_GT(clip.duration, 0.5) << name;
    for (const auto& ch : clip.channels) {
      ASSERT_GE(ch.node, 0);
      ASSERT_LT(ch.node, static_cast<int>(asset_->nodes.size()));
      ASSERT_LT(ch.sampler, static_cast<int>(clip.samplers.size()));
      EXPECT_DOUBLE_EQ(clip.samplers[ch.sampler].input.back(), clip.duration);
    }
    // No part of the body sinks into the ground at any time.
    double lowest = INFINITY;
    for (int i = 0; i <= 40; ++i)
      lowest =
          std::min(lowest, min_y(pose_at(*asset_, *data_, name, clip.duration * i / 40).vertices));
    std::cout << name << ": duration " << clip.duration << " s, lowest vertex " << lowest << " m\n";
    EXPECT_GT(lowest, -0.015) << name;
  }
  // Clip at time 0 is the rest pose for the ones that start standing.
  const Posed rest = pose_at(*asset_, *data_, "", 0);
  for (const char* name : {"graze", "sit", "jump"}) {
    const Posed p = pose_at(*asset_, *data_, name, 0);
    double e = 0;
    for (std::size_t v = 0; v < p.vertices.size(); ++v)
      e = std::max(e, (p.vertices[v] - rest.vertices[v]).norm());
    EXPECT_LT(e, 1e-9) << name;
  }
}

TEST_F(Quadruped, WalkLoopsAndMovesFeetAlternately) {
  const RiggedAsset& a = *asset_;
  const double T = a.clips[a.find_clip("walk")].duration;
  const Posed p0 = pose_at(a, *data_, "walk", 0), p1 = pose_at(a, *data_, "walk", T);
  double loop = 0;
  for (std::size_t v = 0; v < p0.vertices.size(); ++v)
    loop = std::max(loop, (p0.vertices[v] - p1.vertices[v]).norm());
  EXPECT_LT(loop, 1e-9);
  const Posed rest = pose_at(a, *data_, "", 0);
  const int n = 60;
  std::array<std::vector<double>, 4> z, y;
  for (int i = 0; i < n; ++i) {
    const Posed p = pose_at(a, *data_, "walk", T * i / n);
    int down = 0;
    for (int f = 0; f < 4; ++f) {
      const Vec3 q = position(p, joint_node(a, kFeet[f]));
      z[f].push_back(q.z());
      y[f].push_back(q.y());
      down += q.y() < position(rest, joint_node(a, kFeet[f])).y() + 0.005;
    }
    EXPECT_GE(down, 2) << "t=" << T * i / n;
  }
  auto corr = [&](const std::vector<double>& u, const std::vector<double>& w) {
    double mu = 0, mw = 0;
    for (int i = 0; i < n; ++i) mu += u[i] / n, mw += w[i] / n;
    double c = 0, su = 0, sw = 0;
    for (int i = 0; i < n; ++i)
      c += (u[i] - mu) * (w[i] - mw), su += (u[i] - mu) * (u[i] - mu),
          sw += (w[i] - mw) * (w[i] - mw);
    return c / std::sqrt(su * sw);
  };
  const double hind = corr(z[0], z[1]), front = corr(z[2], z[3]);
  std::cout << "walk: left/right foot z correlation hind " << hind << ", front " << front << "\n";
  // Half a cycle apart: strongly anti-correlated (not -1: stance and swing take unequal time).
  EXPECT_LT(hind, -0.6);
  EXPECT_LT(front, -0.6);
  for (int f = 0; f < 4; ++f) {
    const double rest_y = position(rest, joint_node(a, kFeet[f])).y();
    const double lift = *std::max_element(y[f].begin(), y[f].end()) - rest_y;
    const double swing =
        *std::max_element(z[f].begin(), z[f].end()) - *std::min_element(z[f].begin(), z[f].end());
    EXPECT_GT(lift, 0.03) << kFeet[f];
    EXPECT_GT(swing, 0.1) << kFeet[f];
  }
}

TEST_F(Quadruped, GrazeLowersTheHeadToTheGround) {
  const RiggedAsset& a = *asset_;
  const int head = joint_node(a, "head");
  const Posed rest = pose_at(a, *data_, "", 0);
  const Posed down = pose_at(a, *data_, "graze", 1.5);
  EXPECT_LT(position(down, head).y(), position(rest, head).y() - 0.25);
  double head_low = INFINITY;
  for (std::size_t v : vertices_of(a, *data_, {"head"}))
    head_low = std::min(head_low, down.vertices[v].y());
  std::cout << "graze: head joint " << position(rest, head).y() << " -> "
            << position(down, head).y() << " m, lowest head vertex " << head_low << " m\n";
  EXPECT_LT(head_low, 0.12);
  EXPECT_GT(head_low, -0.01);
  for (const char* f : kFeet)
    EXPECT_LT((position(down, joint_node(a, f)) - position(rest, joint_node(a, f))).norm(), 1e-3)
        << f;
}

TEST_F(Quadruped, SitLowersTheRearOnFoldedHindLegs) {
  const RiggedAsset& a = *asset_;
  const Posed rest = pose_at(a, *data_, "", 0);
  const Posed sat = pose_at(a, *data_, "sit", a.clips[a.find_clip("sit")].duration);
  const int hips = joint_node(a, "hips"), tail = joint_node(a, "tail1"),
            head = joint_node(a, "head");
  std::cout << "sit: hips " << position(rest, hips).y() << " -> " << position(sat, hips).y()
            << " m\n";
  EXPECT_LT(position(sat, hips).y(), position(rest, hips).y() - 0.15);
  EXPECT_LT(position(sat, tail).y(), position(rest, tail).y() - 0.2);
  EXPECT_GT(position(sat, head).y(), position(rest, head).y() - 0.05);  // head stays up
  for (const char* f : {"front_foot_L", "front_foot_R"})
    EXPECT_LT((position(sat, joint_node(a, f)) - position(rest, joint_node(a, f))).norm(), 0.03)
        << f;
  for (const char* f : {"hind_foot_L", "hind_foot_R"})
    EXPECT_LT(position(sat, joint_node(a, f)).y(), 0.06) << f;
  // The rear comes close to the ground.
  double rump = INFINITY;
  for (std::size_t v : vertices_of(a, *data_, {"hips"})) rump = std::min(rump, sat.vertices[v].y());
  EXPECT_LT(rump, 0.08);
}

TEST_F(Quadruped, JumpLeavesTheGroundAtMidTime) {
  const RiggedAsset& a = *asset_;
  const double T = a.clips[a.find_clip("jump")].duration;
  const Posed start = pose_at(a, *data_, "jump", 0), mid = pose_at(a, *data_, "jump", T / 2),
              end = pose_at(a, *data_, "jump", T);
  std::cout << "jump: lowest vertex at mid-time " << min_y(mid.vertices) << " m\n";
  EXPECT_NEAR(min_y(start.vertices), 0.0, 1e-9);
  EXPECT_GT(min_y(mid.vertices), 0.1);
  EXPECT_NEAR(min_y(end.vertices), 0.0, 1e-6);
  const int hips = joint_node(a, "hips");
  EXPECT_GT(position(end, hips).z(), position(start, hips).z() + 0.4);
  // Crouch first: the hips go down before they go up.
  EXPECT_LT(position(pose_at(a, *data_, "jump", 0.3), hips).y(), position(start, hips).y() - 0.05);
}

TEST(TwoBoneCylinder, BendsAtTheJoint) {
  const double L = 2.0, r = 0.2;
  const RiggedAsset a = make_two_bone_cylinder(L, r);
  ASSERT_EQ(a.skins.size(), 1u);
  EXPECT_EQ(a.skins[0].joints.size(), 2u);
  for (const auto& c : check_rig(a))
    EXPECT_EQ(c.status, CheckStatus::Pass) << c.name << ": " << c.message;
  const SkinningData d = prepare_skinning(a);
  const Posed rest = pose_at(a, d, "", 0), bent = pose_at(a, d, "bend", 1.0);
  const auto& tris = d.triangles;
  EXPECT_EQ(unmatched_edges(rest.vertices, tris), 0u);
  EXPECT_NEAR(signed_volume(rest.vertices, tris), 6 * r * r * std::sin(std::numbers::pi / 6) * L,
              1e-9);  // 12-gon prism
  // The top centre swings around the joint at (0, L/2, 0) by 90 degrees about +z.
  const std::size_t top = rest.vertices.size() - 1;
  ASSERT_TRUE(rest.vertices[top].isApprox(Vec3(0, L, 0)));
  EXPECT_TRUE(bent.vertices[top].isApprox(Vec3(-L / 2, L / 2, 0), 1e-9))
      << bent.vertices[top].transpose();
  // The bottom stays.
  EXPECT_TRUE(bent.vertices[top - 1].isApprox(Vec3(0, 0, 0)));
}

// ---- scene kit ----

void expect_valid(const TriangleMesh& m, const std::string& what) {
  ASSERT_EQ(m.triangle_material.size(), m.triangles.size()) << what;
  ASSERT_FALSE(m.materials.empty()) << what;
  for (const Vec3i& t : m.triangles)
    for (int k = 0; k < 3; ++k)
      ASSERT_TRUE(t[k] >= 0 && t[k] < static_cast<int>(m.vertices.size())) << what;
  for (int mat : m.triangle_material)
    ASSERT_TRUE(mat >= 0 && mat < static_cast<int>(m.materials.size())) << what;
  EXPECT_GT(min_triangle_area(m.vertices, m.triangles), 1e-8)
      << what << " has a degenerate triangle";
}

void expect_closed_solid(const TriangleMesh& m, double volume, double tol,
                         const std::string& what) {
  expect_valid(m, what);
  EXPECT_EQ(unmatched_edges(m.vertices, m.triangles), 0u) << what;
  const double v = signed_volume(m.vertices, m.triangles);
  EXPECT_GT(v, 0) << what;
  if (volume > 0) {
    EXPECT_NEAR(v, volume, tol) << what;
  }
  EXPECT_NEAR(min_y(m.vertices), 0.0, 1e-12) << what << " stands on the ground";
}

TEST(SceneKit, GroundFacesUp) {
  const TriangleMesh g = make_ground(5.0);
  expect_valid(g, "ground");
  double area = 0;
  for (const Vec3i& t : g.triangles) {
    const Vec3 n = (g.vertices[t[1]] - g.vertices[t[0]]).cross(g.vertices[t[2]] - g.vertices[t[0]]);
    EXPECT_GT(n.normalized().y(), 1 - 1e-12);
    area += 0.5 * n.norm();
  }
  EXPECT_NEAR(area, 100.0, 1e-9);
  for (const Vec3& v : g.vertices) EXPECT_EQ(v.y(), 0.0);
}

TEST(SceneKit, PropsAreClosedOutwardSolids) {
  expect_closed_solid(make_box(Vec3(-1, 0, 0), Vec3(1, 0.5, 2), Vec4(1, 0, 0, 1)), 2.0, 1e-12,
                      "box");
  const int n = 4;
  const double h = 0.17, dpt = 0.3, w = 1.2;
  expect_closed_solid(make_stairs(n, h, dpt, w), w * dpt * h * n * (n + 1) / 2, 1e-12, "stairs");
  expect_closed_solid(make_stairs(1, 0.2, 0.3, 1.0), 0.06, 1e-12, "one step");
  // Chair and fence are unions of boxes: volume is the sum of theirs (overlaps counted twice).
  expect_closed_solid(make_chair(), 0, 0, "chair");
  expect_closed_solid(make_fence(3.0), 0, 0, "fence");
  const double H = 3.0, R = 0.25;
  expect_closed_solid(make_tree_trunk(H, R), 12 * R * R * std::sin(2 * std::numbers::pi / 24) * H,
                      1e-12, "tree trunk");
  // The stairs' top tread is at steps * step height.
  double top = 0;
  for (const Vec3& v : make_stairs(n, h, dpt, w).vertices) top = std::max(top, v.y());
  EXPECT_NEAR(top, n * h, 1e-12);
}

TEST(SceneKit, ExampleScenesAreGroundPlusProp) {
  const std::size_t ground = make_ground().triangles.size();
  for (const std::string& name : example_scene_names()) {
    const TriangleMesh s = make_example_scene(name);
    expect_valid(s, name);
    EXPECT_GE(bbox_diagonal(s.vertices), 10.0 * std::sqrt(2.0))
        << name << " includes the 10 m ground";
    if (name == "meadow") {
      EXPECT_EQ(s.triangles.size(), ground);
    } else {
      EXPECT_GT(s.triangles.size(), ground) << name;
    }
    EXPECT_GE(s.materials.size(), name == "meadow" ? 1u : 2u);
  }
  try {
    make_example_scene("volcano");
    FAIL() << "no exception";
  } catch (const InvalidInput& e) {
    const std::string msg = e.what();
    EXPECT_NE(msg.find("volcano"), std::string::npos) << msg;
    for (const std::string& name : example_scene_names())
      EXPECT_NE(msg.find(name), std::string::npos) << msg;
  }
}

}  // namespace
}  // namespace a3syn
