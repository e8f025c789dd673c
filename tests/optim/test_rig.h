#pragma once
// Fixtures built in code: a small branching skinned rig ("creature") with a non-joint root
// carrying a non-uniform scale, rest rotations on every joint, one joint given by a raw
// matrix, tube geometry with outward triangles and two influences per vertex.
#include <cmath>
#include <random>
#include <vector>

#include "a3syn/asset/asset.h"
#include "a3syn/core/random_vec.h"
#include "a3syn/optim/articulation.h"
#include "a3syn/rig/forward_kinematics.h"
#include "a3syn/rig/pose.h"

namespace a3syn::test {

inline Quat quat_aa(double angle, Vec3 axis) {
  return Quat(Eigen::AngleAxisd(angle, axis.normalized()));
}

//! A node added under parent (-1: a root); its index.
inline int add_test_node(RiggedAsset& a, const std::string& name, int parent, Vec3 t, Quat r,
                         Vec3 s = Vec3::Ones()) {
  Node n;
  n.name = name;
  n.parent = parent;
  n.translation = t;
  n.rotation = r;
  n.scale = s;
  a.nodes.push_back(n);
  const int id = static_cast<int>(a.nodes.size()) - 1;
  if (parent >= 0)
    a.nodes[parent].children.push_back(id);
  else
    a.roots.push_back(id);
  return id;
}

//! The creature's nodes (a non-joint "Armature" root, then the joints); the joints, in skin
//! order.
inline std::vector<int> add_creature_skeleton(RiggedAsset& a, bool raw_matrix_joint) {
  const auto add = [&](const std::string& name, int parent, Vec3 t, Quat r, Vec3 s = Vec3::Ones()) {
    return add_test_node(a, name, parent, t, r, s);
  };
  const int arm =
      add("Armature", -1, Vec3(0.1, -0.2, 0.3), quat_aa(0.3, Vec3(1, 2, 3)), Vec3(1.1, 0.9, 1.2));
  const int root = add("root", arm, Vec3(0, 1, 0), quat_aa(0.2, Vec3(0, 1, 0)));
  const int spine = add("spine", root, Vec3(0, 0.05, 0.5), quat_aa(0.1, Vec3(1, 0, 0)));
  const int neck =
      add("neck", spine, Vec3(0, 0.2, 0.4), quat_aa(-0.3, Vec3(1, 0, 0)), Vec3(0.9, 0.9, 0.9));
  const int head = add("head", neck, Vec3(0, 0.1, 0.25), quat_aa(0.2, Vec3(0, 0, 1)));
  const int fleg = add("front_leg", spine, Vec3(0.1, -0.1, 0.3), quat_aa(0.15, Vec3(0, 0, 1)));
  const int ffoot = add("front_foot", fleg, Vec3(0, -0.45, 0), quat_aa(0.1, Vec3(1, 0, 0)));
  const int bleg = add("back_leg", root, Vec3(-0.1, -0.1, -0.05), quat_aa(-0.1, Vec3(0, 0, 1)));
  const int bfoot = add("back_foot", bleg, Vec3(0, -0.45, 0), quat_aa(-0.2, Vec3(1, 0, 0)));
  const int tail = add("tail", root, Vec3(0, 0.1, -0.2), quat_aa(2.5, Vec3(1, 0, 0)));
  if (raw_matrix_joint) {
    // The tail node as a raw matrix (glTF `matrix`), with a shear so it stays a matrix.
    Node& n = a.nodes[tail];
    n.matrix = n.local_matrix();
    n.matrix(0, 1) += 0.05;
    n.has_matrix = true;
  }
  return {root, spine, neck, head, fleg, ffoot, bleg, bfoot, tail};
}

//! One tube from p0 to p1 (rings x around vertices, outward triangles) skinned to joint ja,
//! blending towards jb along it: wb(t) is jb's weight at t in (0, 1).
template <typename BlendWeight>
void add_tube(Primitive& prim, const Vec3& p0, const Vec3& p1, int ja, int jb,
              const BlendWeight& wb) {
  const int rings = 4, around = 6;
  const Vec3 axis = (p1 - p0).normalized();
  const Vec3 u = axis.cross(Vec3(0.3, 0.5, 0.7)).normalized();
  const Vec3 w = axis.cross(u);
  const int base = static_cast<int>(prim.positions.size());
  for (int r = 0; r < rings; ++r) {
    const double t = (r + 0.5) / rings;
    for (int k = 0; k < around; ++k) {
      const double ang = 2 * M_PI * k / around;
      prim.positions.push_back(p0 + t * (p1 - p0) + 0.06 * (std::cos(ang) * u + std::sin(ang) * w));
      prim.joints.push_back(ja);
      prim.joints.push_back(jb);
      prim.weights.push_back(static_cast<float>(1 - wb(t)));
      prim.weights.push_back(static_cast<float>(wb(t)));
    }
  }
  for (int r = 0; r + 1 < rings; ++r)
    for (int k = 0; k < around; ++k) {
      const int i00 = base + r * around + k, i01 = base + r * around + (k + 1) % around;
      const int i10 = base + (r + 1) * around + k, i11 = base + (r + 1) * around + (k + 1) % around;
      for (Vec3i tri : {Vec3i(i00, i01, i11), Vec3i(i00, i11, i10)}) {
        const Vec3& A = prim.positions[tri[0]];
        const Vec3 n = (prim.positions[tri[1]] - A).cross(prim.positions[tri[2]] - A);
        const Vec3 c = (A + prim.positions[tri[1]] + prim.positions[tri[2]]) / 3.0;
        const Vec3 radial = (c - p0) - axis.dot(c - p0) * axis;
        if (n.dot(radial) < 0) std::swap(tri[1], tri[2]);
        prim.triangles.push_back(tri);
      }
    }
}

inline RiggedAsset make_test_creature(bool raw_matrix_joint = true) {
  RiggedAsset a;
  const std::vector<int> joints = add_creature_skeleton(a, raw_matrix_joint);
  // Rest world matrices.
  RigState rest = rest_state(a);
  const auto order = topological_order(a);
  const auto world = forward_kinematics(a, order, rest, {});
  Skin skin;
  skin.name = "skin";
  skin.joints = joints;
  for (int j : joints) skin.inverse_bind.push_back(world[j].inverse());
  a.skins.push_back(skin);
  // Tubes from each joint to its child (or a stub along its local +Y for leaves).
  Primitive prim;
  prim.influences_per_vertex = 2;
  auto joint_index = [&](int node) {
    for (std::size_t k = 0; k < joints.size(); ++k)
      if (joints[k] == node) return static_cast<int>(k);
    return -1;
  };
  for (int j : joints) {
    const Vec3 p0 = world[j].topRightCorner<3, 1>();
    int child = -1;
    for (int c : a.nodes[j].children)
      if (joint_index(c) >= 0) {
        child = c;
        break;
      }
    const Vec3 p1 = child >= 0 ? Vec3(world[child].topRightCorner<3, 1>())
                               : Vec3(p0 + 0.2 * world[j].block<3, 1>(0, 1).normalized());
    const int ja = joint_index(j);
    const int jb = child >= 0 ? joint_index(child)
                              : (a.nodes[j].parent >= 0 ? joint_index(a.nodes[j].parent) : -1);
    add_tube(prim, p0, p1, ja, jb >= 0 ? jb : ja,
             [&](double t) { return child >= 0 ? 0.45 * t : 0.2 * (1 - t); });
  }
  Mesh mesh;
  mesh.name = "body";
  mesh.primitives.push_back(prim);
  a.meshes.push_back(mesh);
  const int body = add_test_node(a, "body", -1, Vec3(5, 5, 5), Quat::Identity());  // skinned
  a.nodes[body].mesh = 0;
  a.nodes[body].skin = 0;
  return a;
}

//! Random parameters with angles up to max_angle per bone (random_vec3: the same draws from
//! GCC and clang).
inline FitParameters random_parameters(int bones, std::mt19937& rng, double max_angle = 0.6) {
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  FitParameters p;
  for (int b = 0; b < bones; ++b) p.A.push_back(max_angle / std::sqrt(3.0) * random_vec3(u, rng));
  p.T.translation = random_vec3(u, rng) * 0.3;
  p.T.rotation = random_vec3(u, rng) * 0.5;
  p.T.log_scale = 0.2 * u(rng);
  return p;
}

//! Central differences of f at x, step h.
template <class F>
VecX central_differences(F&& f, const VecX& x, double h = 1e-6) {
  VecX g(x.size());
  for (int i = 0; i < x.size(); ++i) {
    VecX a = x, b = x;
    a[i] += h;
    b[i] -= h;
    g[i] = (f(a) - f(b)) / (2 * h);
  }
  return g;
}

//! max_i |g_i - ref_i| / max(|ref|_inf, floor): the gradient error relative to its size.
inline double relative_error(const VecX& g, const VecX& ref, double floor = 1e-12) {
  return (g - ref).cwiseAbs().maxCoeff() / std::max(ref.cwiseAbs().maxCoeff(), floor);
}

}  // namespace a3syn::test
