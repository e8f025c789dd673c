#include "a3syn/rig/rig_checks.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <nlohmann/json.hpp>
#include <set>
#include <stdexcept>

#include "a3syn/core/bounding_box.h"
#include "a3syn/core/format.h"
#include "a3syn/rig/forward_kinematics.h"
#include "a3syn/rig/lbs.h"

namespace a3syn {

namespace {

std::string num(double x) { return format("%.3g", x); }

std::string node_label(const RiggedAsset& a, int i) {
  return "node " + std::to_string(i) +
         (a.nodes[i].name.empty() ? "" : " '" + a.nodes[i].name + "'");
}

std::string vertex_label(const RiggedAsset& a, int mesh, int prim, std::size_t v) {
  return "mesh " + std::to_string(mesh) +
         (a.meshes[mesh].name.empty() ? "" : " '" + a.meshes[mesh].name + "'") + " primitive " +
         std::to_string(prim) + " vertex " + std::to_string(v);
}

//! A list of names, the first few spelled out.
std::string name_list(const std::vector<std::string>& names, std::size_t shown = 5) {
  std::string s;
  for (std::size_t i = 0; i < names.size() && i < shown; ++i) s += (i ? ", " : "") + names[i];
  if (names.size() > shown) s += ", ... (" + std::to_string(names.size() - shown) + " more)";
  return s;
}

bool finite(const Mat4& m) { return m.allFinite(); }

struct Findings {
  std::vector<CheckResult> out;
  void add(const std::string& name, CheckStatus s, const std::string& msg) {
    out.push_back({name, s, msg});
  }
};

//! Parents and children in range, finite transforms: one line per problem.
std::vector<std::string> node_problems(const RiggedAsset& a) {
  const int n = static_cast<int>(a.nodes.size());
  std::vector<std::string> fails;
  for (int i = 0; i < n; ++i) {
    const Node& node = a.nodes[i];
    if (node.parent < -1 || node.parent >= n || node.parent == i)
      fails.push_back(node_label(a, i) + " has parent " + std::to_string(node.parent));
    for (int c : node.children)
      if (c < 0 || c >= n)
        fails.push_back(node_label(a, i) + " lists child " + std::to_string(c) + " out of range");
    const bool trs_ok = node.translation.allFinite() && node.rotation.coeffs().allFinite() &&
                        node.scale.allFinite();
    if (!(node.has_matrix ? node.matrix.allFinite() : trs_ok))
      fails.push_back(node_label(a, i) + " has a non-finite transform");
  }
  return fails;
}

//! Walking up from any node must end at a root: the tree depth, or -1 - v when node v is its
//! own ancestor. Each walk stops at the first node whose depth is known, so the whole pass is
//! linear in the node count.
int parent_depth(const RiggedAsset& a) {
  const int n = static_cast<int>(a.nodes.size());
  std::vector<int> node_depth(n, 0);  // 0 unknown, -1 on the current walk
  std::vector<int> walk;
  int depth = 0;
  for (int i = 0; i < n; ++i) {
    walk.clear();
    int v = i;
    while (v >= 0 && node_depth[v] == 0) {
      node_depth[v] = -1;
      walk.push_back(v);
      v = a.nodes[v].parent;
    }
    if (v >= 0 && node_depth[v] < 0) return -1 - v;
    int d = v >= 0 ? node_depth[v] : 0;
    for (auto w = walk.rbegin(); w != walk.rend(); ++w) node_depth[*w] = ++d;
    depth = std::max(depth, d);
  }
  return depth;
}

//! Depth-first search along children lists: a node reachable from itself, or -1.
int children_cycle(const RiggedAsset& a) {
  const int n = static_cast<int>(a.nodes.size());
  std::vector<int> mark(n, 0);  // 0 new, 1 on stack, 2 done
  std::vector<std::pair<int, std::size_t>> stack;
  for (int s = 0; s < n; ++s) {
    if (mark[s]) continue;
    stack.push_back({s, 0});
    mark[s] = 1;
    while (!stack.empty()) {
      auto& [v, k] = stack.back();
      if (k < a.nodes[v].children.size()) {
        const int c = a.nodes[v].children[k++];
        if (mark[c] == 1) return c;
        if (mark[c] == 0) {
          mark[c] = 1;
          stack.push_back({c, 0});
        }
      } else {
        mark[v] = 2;
        stack.pop_back();
      }
    }
  }
  return -1;
}

//! Where children lists, parent links and scene roots disagree: one line per finding.
std::vector<std::string> link_disagreements(const RiggedAsset& a) {
  const int n = static_cast<int>(a.nodes.size());
  std::vector<std::string> warns;
  std::vector<int> listed_parent(n, -1);
  for (int i = 0; i < n; ++i)
    for (int c : a.nodes[i].children) {
      if (listed_parent[c] >= 0 && listed_parent[c] != i)
        warns.push_back(node_label(a, c) + " is listed as a child of two nodes");
      listed_parent[c] = i;
    }
  for (int i = 0; i < n; ++i)
    if (listed_parent[i] != a.nodes[i].parent)
      warns.push_back(node_label(a, i) + " has parent " + std::to_string(a.nodes[i].parent) +
                      " but is listed under " + std::to_string(listed_parent[i]));
  for (int r : a.roots)
    if (r < 0 || r >= n || a.nodes[r].parent >= 0)
      warns.push_back("scene root " + std::to_string(r) + " is not a root node");
  return warns;
}

//! Parents in range, no cycles along parent links or children lists, the two consistent.
//! Returns false when forward kinematics cannot run.
bool check_hierarchy(const RiggedAsset& a, Findings& f) {
  const std::vector<std::string> fails = node_problems(a);
  if (!fails.empty()) {
    f.add("hierarchy", CheckStatus::Fail,
          fails.front() +
              (fails.size() > 1 ? " (" + std::to_string(fails.size()) + " problems)" : ""));
    return false;
  }
  const int depth = parent_depth(a);
  if (depth < 0) {
    f.add("hierarchy", CheckStatus::Fail,
          "cycle in parent links: " + node_label(a, -1 - depth) + " is its own ancestor");
    return false;
  }
  if (const int c = children_cycle(a); c >= 0) {
    f.add("hierarchy", CheckStatus::Fail,
          "cycle in children lists: " + node_label(a, c) + " is reachable from itself");
    return false;
  }
  const std::vector<std::string> warns = link_disagreements(a);
  if (!warns.empty()) {
    f.add("hierarchy", CheckStatus::Warn,
          "parent links and children lists disagree: " + warns.front() +
              (warns.size() > 1 ? " (" + std::to_string(warns.size()) + " findings)" : "") +
              "; parent links are used");
  } else {
    f.add("hierarchy", CheckStatus::Pass,
          std::to_string(a.nodes.size()) + " nodes, acyclic, depth " + std::to_string(depth) +
              ", parent links and children lists agree");
  }
  return true;
}

//! Node -> mesh/skin indices, skin joints and inverse binds. Returns false when skinning cannot
//! run.
bool check_references(const RiggedAsset& a, Findings& f) {
  const int n = static_cast<int>(a.nodes.size());
  std::vector<std::string> fails;
  std::vector<std::string> warns;
  for (int i = 0; i < n; ++i) {
    const Node& node = a.nodes[i];
    if (node.mesh >= static_cast<int>(a.meshes.size()) || node.mesh < -1)
      fails.push_back(node_label(a, i) + " names mesh " + std::to_string(node.mesh));
    if (node.skin >= static_cast<int>(a.skins.size()) || node.skin < -1)
      fails.push_back(node_label(a, i) + " names skin " + std::to_string(node.skin));
  }
  std::size_t joints = 0;
  for (std::size_t s = 0; s < a.skins.size(); ++s) {
    const Skin& skin = a.skins[s];
    joints += skin.joints.size();
    if (skin.inverse_bind.size() != skin.joints.size())
      fails.push_back("skin " + std::to_string(s) + " has " + std::to_string(skin.joints.size()) +
                      " joints but " + std::to_string(skin.inverse_bind.size()) +
                      " inverse bind matrices");
    for (int j : skin.joints)
      if (j < 0 || j >= n)
        fails.push_back("skin " + std::to_string(s) + " names joint node " + std::to_string(j));
    if (std::set<int>(skin.joints.begin(), skin.joints.end()).size() != skin.joints.size())
      warns.push_back("skin " + std::to_string(s) + " lists a joint node twice");
    if (skin.joints.empty()) warns.push_back("skin " + std::to_string(s) + " has no joints");
  }
  if (!fails.empty()) {
    f.add("skin-references", CheckStatus::Fail,
          fails.front() +
              (fails.size() > 1 ? " (" + std::to_string(fails.size()) + " problems)" : ""));
    return false;
  }
  if (!warns.empty())
    f.add("skin-references", CheckStatus::Warn, name_list(warns, 2));
  else
    f.add("skin-references", CheckStatus::Pass,
          std::to_string(a.skins.size()) + " skins, " + std::to_string(joints) +
              " joints, all references valid");
  return true;
}

struct WeightStats {
  std::size_t rows = 0, non_finite = 0, negative = 0, bad_index = 0, padding_bad_index = 0,
              no_influence = 0, off = 0;
  std::size_t unweighted_prims = 0, unweighted_vertices = 0, bad_layout = 0;
  std::string first_non_finite, first_bad_index, first_no_influence, most_negative_at, worst_at,
      bad_layout_at;
  double most_negative = 0, worst_dev = 0, worst_sum = 1;
  int bad_index_value = 0, bad_index_joints = 0;
  std::vector<std::vector<bool>> used;  // per skin, per joint
};

WeightStats scan_weights(const RiggedAsset& a, const RigCheckOptions& o) {
  WeightStats st;
  st.used.resize(a.skins.size());
  for (std::size_t s = 0; s < a.skins.size(); ++s)
    st.used[s].assign(a.skins[s].joints.size(), false);
  std::set<std::pair<int, int>>
      seen;  // (mesh, skin) pairs: a mesh shared by nodes is scanned once per skin
  for (const Node& node : a.nodes) {
    if (node.mesh < 0 || node.skin < 0 || !seen.insert({node.mesh, node.skin}).second) continue;
    const int joint_count = static_cast<int>(a.skins[node.skin].joints.size());
    const Mesh& mesh = a.meshes[node.mesh];
    for (std::size_t pi = 0; pi < mesh.primitives.size(); ++pi) {
      const Primitive& p = mesh.primitives[pi];
      const std::size_t nv = p.positions.size();
      const int K = p.influences_per_vertex;
      if (K <= 0) {
        ++st.unweighted_prims;
        st.unweighted_vertices += nv;
        continue;
      }
      if (p.joints.size() != nv * K || p.weights.size() != nv * K) {
        if (st.bad_layout++ == 0)
          st.bad_layout_at = vertex_label(a, node.mesh, static_cast<int>(pi), 0);
        continue;
      }
      for (std::size_t v = 0; v < nv; ++v) {
        ++st.rows;
        double sum = 0;
        bool row_finite = true;
        for (int k = 0; k < K; ++k) {
          const double w = p.weights[v * K + k];
          const int j = p.joints[v * K + k];
          if (!std::isfinite(w)) {
            row_finite = false;
            if (st.non_finite++ == 0)
              st.first_non_finite = vertex_label(a, node.mesh, static_cast<int>(pi), v);
            continue;
          }
          if (w < 0 && (st.negative++ == 0 || w < st.most_negative)) {
            st.most_negative = w;
            st.most_negative_at = vertex_label(a, node.mesh, static_cast<int>(pi), v);
          }
          const bool valid = j >= 0 && j < joint_count;
          if (!valid) {
            // Zero weights naming a missing joint are harmless padding; positive ones are not.
            if (w > 0) {
              if (st.bad_index++ == 0) {
                st.first_bad_index = vertex_label(a, node.mesh, static_cast<int>(pi), v);
                st.bad_index_value = j;
                st.bad_index_joints = joint_count;
              }
            } else {
              ++st.padding_bad_index;
            }
            continue;
          }
          if (w > 0) {
            sum += w;
            st.used[node.skin][j] = true;
          }
        }
        if (!row_finite) continue;
        if (!(sum > 0)) {
          if (st.no_influence++ == 0)
            st.first_no_influence = vertex_label(a, node.mesh, static_cast<int>(pi), v);
          continue;
        }
        const double dev = std::abs(sum - 1);
        if (dev > o.weight_sum_tolerance) ++st.off;
        if (dev > st.worst_dev) {
          st.worst_dev = dev;
          st.worst_sum = sum;
          st.worst_at = vertex_label(a, node.mesh, static_cast<int>(pi), v);
        }
      }
    }
  }
  return st;
}

void report_weights(const RiggedAsset& a, const WeightStats& st, const RigCheckOptions& o,
                    Findings& f) {
  const std::string rows = std::to_string(st.rows);
  if (st.bad_layout)
    f.add("weights-layout", CheckStatus::Fail,
          std::to_string(st.bad_layout) +
              " primitives have joint/weight arrays that do not match their vertex count (first: " +
              st.bad_layout_at + ")");
  if (st.non_finite)
    f.add("weights-finite", CheckStatus::Fail,
          std::to_string(st.non_finite) +
              " weights are NaN or infinite (first: " + st.first_non_finite + ")");
  else
    f.add("weights-finite", CheckStatus::Pass, "all weights of " + rows + " rows are finite");
  if (st.negative)
    f.add("weights-non-negative", CheckStatus::Warn,
          std::to_string(st.negative) + " weights are negative, most negative " +
              num(st.most_negative) + " (" + st.most_negative_at + "); skinning ignores them");
  else
    f.add("weights-non-negative", CheckStatus::Pass, "no negative weights");
  if (st.bad_index)
    f.add("joint-indices", CheckStatus::Fail,
          std::to_string(st.bad_index) +
              " weighted influences name a joint outside the skin (first: " + st.first_bad_index +
              " names joint " + std::to_string(st.bad_index_value) + " of " +
              std::to_string(st.bad_index_joints) + ")");
  else if (st.padding_bad_index)
    f.add("joint-indices", CheckStatus::Warn,
          std::to_string(st.padding_bad_index) +
              " zero-weight influences name a joint outside the skin (harmless padding)");
  else
    f.add("joint-indices", CheckStatus::Pass, "every influence names a joint of its skin");
  if (st.off)
    f.add("weights-normalised", CheckStatus::Warn,
          "worst row sums to " + num(st.worst_sum) + " (" + st.worst_at + "); " +
              std::to_string(st.off) + " of " + rows + " rows are off by more than " +
              num(o.weight_sum_tolerance) + " (skinning renormalises)");
  else
    f.add("weights-normalised", CheckStatus::Pass,
          rows + " rows sum to 1 within " + num(o.weight_sum_tolerance) + " (worst deviation " +
              num(st.worst_dev) + ")");
  const std::size_t lost = st.no_influence + st.unweighted_vertices;
  if (lost) {
    std::string msg = std::to_string(lost) +
                      " skinned vertices have no influence and stay at their bind position";
    if (st.no_influence) msg += " (first: " + st.first_no_influence + ")";
    if (st.unweighted_prims)
      msg +=
          "; " + std::to_string(st.unweighted_prims) + " skinned primitives have no JOINTS/WEIGHTS";
    f.add("vertices-influenced", CheckStatus::Warn, msg);
  } else {
    f.add("vertices-influenced", CheckStatus::Pass,
          "every skinned vertex has at least one influence");
  }
  // Counted per joint node: skins sharing a skeleton (one per mesh part) count each bone once.
  std::map<int, bool> node_used;
  for (std::size_t s = 0; s < a.skins.size(); ++s)
    for (std::size_t j = 0; j < a.skins[s].joints.size(); ++j)
      node_used[a.skins[s].joints[j]] |= st.used[s][j];
  std::vector<std::string> idle;
  const std::size_t total = node_used.size();
  for (const auto& [node, used] : node_used)
    if (!used)
      idle.push_back(a.nodes[node].name.empty() ? "node " + std::to_string(node)
                                                : a.nodes[node].name);
  // Joints without vertices are usually helpers (roots, IK targets, end bones): worth a note, not a
  // warning.
  f.add("joints-used", CheckStatus::Pass,
        idle.empty() ? "all " + std::to_string(total) + " joints influence vertices"
                     : std::to_string(idle.size()) + " of " + std::to_string(total) +
                           " joints influence no vertex (helper bones?): " + name_list(idle));
}

bool check_inverse_binds(const RiggedAsset& a, Findings& f) {
  std::vector<std::string> fails;
  std::size_t non_affine = 0, count = 0;
  for (std::size_t s = 0; s < a.skins.size(); ++s)
    for (std::size_t j = 0; j < a.skins[s].inverse_bind.size(); ++j) {
      ++count;
      const Mat4& m = a.skins[s].inverse_bind[j];
      const std::string where = "skin " + std::to_string(s) + " joint " + std::to_string(j);
      if (!finite(m)) {
        fails.push_back(where + " is not finite");
        continue;
      }
      const Mat3 A = m.topLeftCorner<3, 3>();
      const double norm = A.norm();
      if (!(std::abs(A.determinant()) > 1e-12 * norm * norm * norm) || norm == 0) {
        fails.push_back(where + " is singular (det " + num(A.determinant()) + ")");
        continue;
      }
      if ((m.row(3) - Eigen::RowVector4d(0, 0, 0, 1)).cwiseAbs().maxCoeff() > 1e-6) ++non_affine;
    }
  if (!fails.empty()) {
    f.add("inverse-binds", CheckStatus::Fail,
          std::to_string(fails.size()) +
              " inverse bind matrices are unusable (first: " + fails.front() + ")");
    return false;
  }
  if (non_affine)
    f.add("inverse-binds", CheckStatus::Warn,
          std::to_string(non_affine) + " of " + std::to_string(count) +
              " inverse bind matrices have a last row other than 0 0 0 1");
  else
    f.add("inverse-binds", CheckStatus::Pass,
          std::to_string(count) + " inverse bind matrices finite and invertible");
  return true;
}

//! Does the rest pose reproduce the bind mesh? Skins the unmorphed bind positions with the rest
//! pose and compares with where the mesh sits unskinned (its node's world matrix); glTF ignores
//! that node transform for skinned meshes, so a match in skin space (world = bind) counts too.
void check_bind(const RiggedAsset& a, const RigCheckOptions& o, Findings& f) {
  const SkinningData d = prepare_skinning(a);
  const std::vector<Mat4> world = forward_kinematics(a, topological_order(a), rest_state(a), {});
  std::vector<Vec3> skinned;
  lbs(d, slot_matrices(d, world), d.bind_positions, skinned);
  std::vector<Vec3> ref_node, ref_bind;
  double err_node = 0, err_bind = 0;
  std::string worst_at;
  std::size_t checked = 0;
  for (const auto& inst : d.instances) {
    if (inst.skin < 0) continue;
    const Mat4& W = world[inst.node];
    // Vertex index inside the instance back to (primitive, vertex) for the message.
    const Mesh& mesh = a.meshes[inst.mesh];
    std::size_t prim = 0, prim_start = 0;
    for (std::size_t v = 0; v < inst.vertex_count; ++v) {
      while (prim + 1 < mesh.primitives.size() &&
             v >= prim_start + mesh.primitives[prim].positions.size())
        prim_start += mesh.primitives[prim++].positions.size();
      const std::size_t g = inst.first_vertex + v;
      const Vec3 b = d.bind_positions[g];
      const Vec3 rn = W.topLeftCorner<3, 3>() * b + W.topRightCorner<3, 1>();
      ref_node.push_back(rn);
      ref_bind.push_back(b);
      if (d.slot[g * d.influences] < 0) continue;  // no influence: reported by vertices-influenced
      ++checked;
      const double en = (skinned[g] - rn).norm();
      if (en > err_node) {
        err_node = en;
        worst_at = vertex_label(a, inst.mesh, static_cast<int>(prim), v - prim_start);
      }
      err_bind = std::max(err_bind, (skinned[g] - b).norm());
    }
  }
  if (checked == 0) {
    f.add("bind-matches-rest", CheckStatus::Pass, "no skinned vertices to compare");
    return;
  }
  const double diag_node = std::max(bbox_diagonal(ref_node), 1e-12),
               diag_bind = std::max(bbox_diagonal(ref_bind), 1e-12);
  const double rel_node = err_node / diag_node, rel_bind = err_bind / diag_bind;
  // Influencing joints whose world * inverse bind is not the mesh node's world matrix: where a
  // mismatch comes from.
  std::size_t off_joints = 0, joints = 0;
  std::set<int> seen_slots;
  for (const auto& inst : d.instances) {
    if (inst.skin < 0) continue;
    const Mat4& W = world[inst.node];
    for (std::size_t g = inst.first_vertex; g < inst.first_vertex + inst.vertex_count; ++g)
      for (int k = 0; k < d.influences; ++k) {
        const int slot = d.slot[g * d.influences + k];
        if (slot < 0 || !seen_slots.insert(slot).second) continue;
        ++joints;
        const Mat4 M = world[d.slot_node[slot]] * d.slot_inverse_bind[slot];
        const double rot =
            (M.topLeftCorner<3, 3>() - W.topLeftCorner<3, 3>()).cwiseAbs().maxCoeff() /
            std::max(W.topLeftCorner<3, 3>().cwiseAbs().maxCoeff(), 1e-12);
        const double tr = (M.topRightCorner<3, 1>() - W.topRightCorner<3, 1>()).norm() / diag_node;
        if (rot > o.bind_tolerance || tr > o.bind_tolerance) ++off_joints;
      }
  }
  const std::string counts = std::to_string(checked) + " vertices";
  if (rel_node <= o.bind_tolerance) {
    f.add("bind-matches-rest", CheckStatus::Pass,
          "rest pose reproduces the bind mesh: max error " + num(rel_node) +
              " of the bbox diagonal " + num(diag_node) + " (" + counts + ")");
  } else if (rel_bind <= o.bind_tolerance) {
    f.add("bind-matches-rest", CheckStatus::Pass,
          "rest pose reproduces the bind mesh in skin space: max error " + num(rel_bind) +
              " of the bbox diagonal " + num(diag_bind) +
              " (the skinned mesh's node transform is not identity; glTF ignores it)");
  } else {
    f.add("bind-matches-rest", CheckStatus::Warn,
          "rest pose differs from the bind mesh: max error " + num(rel_node) +
              " of the bbox diagonal " + num(diag_node) + " (" + worst_at + "); " +
              std::to_string(off_joints) + " of " + std::to_string(joints) +
              " influencing joints have world * inverse bind != the mesh node's world");
  }
}

//! Non-uniform (or mirroring) scale on joints or their ancestors: rotations below it shear.
void check_scale(const RiggedAsset& a, Findings& f) {
  const int n = static_cast<int>(a.nodes.size());
  std::vector<bool> chain(n, false);
  for (const Skin& skin : a.skins)
    for (int j : skin.joints)
      for (int v = j; v >= 0 && !chain[v]; v = a.nodes[v].parent) chain[v] = true;
  std::vector<std::string> bad, mirrored;
  std::size_t in_chain = 0;
  for (int i = 0; i < n; ++i) {
    if (!chain[i]) continue;
    ++in_chain;
    const Node& node = a.nodes[i];
    Vec3 s = node.scale;
    bool shear = false;
    if (node.has_matrix) {
      const Mat3 A = node.matrix.topLeftCorner<3, 3>();
      s = A.colwise().norm().transpose();
      if (A.determinant() < 0) s.x() = -s.x();
      const Mat3 G = A.transpose() * A;
      shear = (G - Mat3(G.diagonal().asDiagonal())).cwiseAbs().maxCoeff() >
              1e-6 * G.diagonal().maxCoeff();
    }
    const Vec3 m = s.cwiseAbs();
    const std::string name = node.name.empty() ? "node " + std::to_string(i) : node.name;
    if (shear || m.maxCoeff() > m.minCoeff() * (1 + 1e-4))
      bad.push_back(name + (shear ? " (sheared)"
                                  : " (" + num(s.x()) + " " + num(s.y()) + " " + num(s.z()) + ")"));
    else if (s.prod() < 0)
      mirrored.push_back(name);
  }
  if (!bad.empty())
    f.add("uniform-scale", CheckStatus::Warn,
          std::to_string(bad.size()) +
              " nodes in joint chains have non-uniform scale (posed children shear): " +
              name_list(bad));
  else if (!mirrored.empty())
    f.add("uniform-scale", CheckStatus::Warn,
          std::to_string(mirrored.size()) +
              " nodes in joint chains mirror (negative scale): " + name_list(mirrored));
  else
    f.add("uniform-scale", CheckStatus::Pass,
          "all " + std::to_string(in_chain) + " nodes in joint chains scale uniformly");
}

}  // namespace

//! A file without a skinned mesh has nothing to pose (a scene or a static model): every
//! command that fits would call it unusable, so check says so too.
void check_skinned_mesh(const RiggedAsset& a, Findings& f) {
  int skinned = 0;
  for (const Node& node : a.nodes) skinned += node.mesh >= 0 && node.skin >= 0;
  if (skinned == 0)
    f.add("skinned-mesh", CheckStatus::Fail,
          "no mesh node uses a skin: nothing to pose (a scene or a static model?)");
  else
    f.add("skinned-mesh", CheckStatus::Pass, std::to_string(skinned) + " skinned mesh node(s)");
}

std::vector<CheckResult> check_rig(const RiggedAsset& asset, const RigCheckOptions& options) {
  Findings f;
  check_skinned_mesh(asset, f);
  const bool tree_ok = check_hierarchy(asset, f);
  const bool refs_ok = check_references(asset, f);
  bool skin_ok = false;
  if (refs_ok) {
    const WeightStats st = scan_weights(asset, options);
    report_weights(asset, st, options, f);
    skin_ok = st.bad_index == 0 && st.bad_layout == 0;
  }
  const bool binds_ok = refs_ok && check_inverse_binds(asset, f);
  if (tree_ok && refs_ok) check_scale(asset, f);
  if (tree_ok && skin_ok && binds_ok) {
    try {
      check_bind(asset, options, f);
    } catch (const std::exception& e) {
      // The checks above should have caught whatever stops skinning; report rather than throw.
      f.add("bind-matches-rest", CheckStatus::Warn, std::string("not checked: ") + e.what());
    }
  } else {
    f.add("bind-matches-rest", CheckStatus::Warn,
          "not checked: the rig has failures above that stop skinning");
  }
  return f.out;
}

bool any_failed(const std::vector<CheckResult>& results) {
  return std::any_of(results.begin(), results.end(),
                     [](const CheckResult& r) { return r.status == CheckStatus::Fail; });
}

const char* to_string(CheckStatus s) {
  switch (s) {
    case CheckStatus::Pass:
      return "PASS";
    case CheckStatus::Warn:
      return "WARN";
    case CheckStatus::Fail:
      return "FAIL";
  }
  return "?";
}

nlohmann::json to_json(const std::vector<CheckResult>& results) {
  nlohmann::json checks = nlohmann::json::array();
  CheckStatus worst = CheckStatus::Pass;
  for (const CheckResult& r : results) {
    checks.push_back({{"name", r.name}, {"status", to_string(r.status)}, {"message", r.message}});
    worst = std::max(worst, r.status);
  }
  return {{"checks", checks}, {"status", to_string(worst)}};
}

}  // namespace a3syn
