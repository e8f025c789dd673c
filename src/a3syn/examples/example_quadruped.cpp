#include "a3syn/examples/example_quadruped.h"

#include <algorithm>
#include <cmath>
#include <functional>
#include <numbers>

#include "a3syn/core/errors.h"
#include "a3syn/examples/example_quadruped_skeleton.h"
#include "a3syn/rig/forward_kinematics.h"

namespace a3syn {

namespace quadruped {

Mat3 rot_x(double a) { return Eigen::AngleAxisd(a, Vec3::UnitX()).toRotationMatrix(); }

Skeleton design_skeleton() {
  Skeleton s;
  // Design units: about 1 from nose to tail base, facing +z, y up, left side at +x.
  // Legs zig-zag like a dog's: hind knee forward and hock back, front elbow back and wrist forward.
  struct Def {
    const char* name;
    int parent;
    Vec3 head, tail;
  };
  const double hx = 0.085;
  const Def defs[N] = {
      {"hips", -1, {0, 0.50, -0.26}, {0, 0.51, -0.12}},
      {"spine1", kHips, {0, 0.51, -0.12}, {0, 0.52, 0.02}},
      {"spine2", kSpine1, {0, 0.52, 0.02}, {0, 0.53, 0.16}},
      {"spine3", kSpine2, {0, 0.53, 0.16}, {0, 0.57, 0.26}},
      {"neck", kSpine3, {0, 0.57, 0.26}, {0, 0.74, 0.37}},
      {"head", kNeck, {0, 0.74, 0.37}, {0, 0.66, 0.62}},
      {"tail1", kHips, {0, 0.52, -0.38}, {0, 0.47, -0.50}},
      {"tail2", kTail1, {0, 0.47, -0.50}, {0, 0.41, -0.61}},
      {"tail3", kTail2, {0, 0.41, -0.61}, {0, 0.35, -0.71}},
      {"hind_upper_L", kHips, {hx, 0.47, -0.27}, {hx, 0.27, -0.21}},
      {"hind_lower_L", kHindUpperL, {hx, 0.27, -0.21}, {hx, 0.09, -0.29}},
      {"hind_foot_L", kHindLowerL, {hx, 0.09, -0.29}, {hx, 0.03, -0.21}},
      {"hind_upper_R", kHips, {-hx, 0.47, -0.27}, {-hx, 0.27, -0.21}},
      {"hind_lower_R", kHindUpperR, {-hx, 0.27, -0.21}, {-hx, 0.09, -0.29}},
      {"hind_foot_R", kHindLowerR, {-hx, 0.09, -0.29}, {-hx, 0.03, -0.21}},
      {"front_upper_L", kSpine3, {hx, 0.49, 0.17}, {hx, 0.30, 0.13}},
      {"front_lower_L", kFrontUpperL, {hx, 0.30, 0.13}, {hx, 0.10, 0.16}},
      {"front_foot_L", kFrontLowerL, {hx, 0.10, 0.16}, {hx, 0.03, 0.21}},
      {"front_upper_R", kSpine3, {-hx, 0.49, 0.17}, {-hx, 0.30, 0.13}},
      {"front_lower_R", kFrontUpperR, {-hx, 0.30, 0.13}, {-hx, 0.10, 0.16}},
      {"front_foot_R", kFrontLowerR, {-hx, 0.10, 0.16}, {-hx, 0.03, 0.21}},
  };
  for (int j = 0; j < N; ++j) {
    s.name[j] = defs[j].name;
    s.parent[j] = defs[j].parent;
    s.head[j] = defs[j].head;
    s.tail[j] = defs[j].tail;
  }
  return transformed(s, 1.0, 0.0);
}

Skeleton transformed(const Skeleton& in, double scale, double dy) {
  Skeleton s = in;
  const Vec3 shift(0, dy, 0);
  for (int j = 0; j < N; ++j) {
    s.head[j] = scale * in.head[j] + shift;
    s.tail[j] = scale * in.tail[j] + shift;
    const Vec3 d = s.tail[j] - s.head[j];
    s.pitch[j] = std::atan2(d.z(), d.y());
  }
  for (int j = 0; j < N; ++j) {
    const int p = s.parent[j];
    s.local_pitch[j] = p < 0 ? s.pitch[j] : s.pitch[j] - s.pitch[p];
    s.local_offset[j] = p < 0 ? s.head[j] : Vec3(rot_x(-s.pitch[p]) * (s.head[j] - s.head[p]));
  }
  return s;
}

}  // namespace quadruped

namespace {

using namespace quadruped;

//! Triangles of one body part with its vertices, before splitting by material.
struct Part {
  std::vector<Vec3> positions;
  std::vector<Vec3i> triangles;
  std::vector<int> triangle_material;
  std::vector<int> bones;  //!< joints allowed to influence this part
};

//! A cross-section along a tube: centre and the two half-axes (side, up).
struct Section {
  Vec3 centre;
  double rx, ry;
};

//! A closed tube: a pole vertex at each end, elliptical rings between. Frames are parallel-
//! transported from up_hint so bent paths do not twist. Triangles are CCW seen from outside:
//! with side x up = tangent, d(ring angle) x d(path) points outwards.
void add_tube(Part& part, const Vec3& start_pole, const std::vector<Section>& rings,
              const Vec3& end_pole, const Vec3& up_hint, int segments,
              const std::function<int(double)>& material_of_angle) {
  const int base = static_cast<int>(part.positions.size());
  const int n = static_cast<int>(rings.size());
  Vec3 side = Vec3::Zero(), prev_t = Vec3::Zero();
  for (int i = 0; i < n; ++i) {
    const Vec3 before = i == 0 ? start_pole : rings[i - 1].centre;
    const Vec3 after = i + 1 == n ? end_pole : rings[i + 1].centre;
    const Vec3 t = (after - before).normalized();
    if (i == 0) {
      side = up_hint.cross(t).normalized();
    } else {
      side = Quat::FromTwoVectors(prev_t, t) * side;
      side = (side - side.dot(t) * t).normalized();
    }
    const Vec3 up = t.cross(side);
    prev_t = t;
    for (int j = 0; j < segments; ++j) {
      const double a = 2 * std::numbers::pi * j / segments;
      part.positions.push_back(rings[i].centre + rings[i].rx * std::cos(a) * side +
                               rings[i].ry * std::sin(a) * up);
    }
  }
  const int p0 = static_cast<int>(part.positions.size());
  part.positions.push_back(start_pole);
  const int p1 = p0 + 1;
  part.positions.push_back(end_pole);
  auto v = [&](int i, int j) { return base + i * segments + (j % segments); };
  for (int j = 0; j < segments; ++j) {
    const int m = material_of_angle(2 * std::numbers::pi * (j + 0.5) / segments);
    auto add = [&](int a, int b, int c) {
      part.triangles.emplace_back(a, b, c);
      part.triangle_material.push_back(m);
    };
    add(p0, v(0, j + 1), v(0, j));
    for (int i = 0; i + 1 < n; ++i) {
      add(v(i, j), v(i, j + 1), v(i + 1, j));
      add(v(i, j + 1), v(i + 1, j + 1), v(i + 1, j));
    }
    add(p1, v(n - 1, j), v(n - 1, j + 1));
  }
}

//! Sections along a polyline of (point, radius) keys, `per_span` sections per span, the key
//! points themselves included; radii interpolate linearly.
std::vector<Section> along(const std::vector<std::pair<Vec3, double>>& keys, int per_span) {
  std::vector<Section> out;
  for (std::size_t k = 0; k + 1 < keys.size(); ++k)
    for (int i = 0; i < per_span; ++i) {
      const double u = static_cast<double>(i) / per_span;
      const double r = (1 - u) * keys[k].second + u * keys[k + 1].second;
      out.push_back({(1 - u) * keys[k].first + u * keys[k + 1].first, r, r});
    }
  out.push_back({keys.back().first, keys.back().second, keys.back().second});
  return out;
}

void add_sphere(Part& part, const Vec3& c, double r, int segments, int material) {
  std::vector<Section> rings;
  const int n = std::max(3, segments / 2);
  for (int i = 1; i < n; ++i) {
    const double a = std::numbers::pi * i / n;
    rings.push_back({c + Vec3(0, 0, -r * std::cos(a)), r * std::sin(a), r * std::sin(a)});
  }
  add_tube(part, c - Vec3(0, 0, r), rings, c + Vec3(0, 0, r), Vec3::UnitY(), segments,
           [=](double) { return material; });
}

double segment_distance(const Vec3& p, const Vec3& a, const Vec3& b) {
  const Vec3 ab = b - a;
  const double t = std::clamp((p - a).dot(ab) / ab.squaredNorm(), 0.0, 1.0);
  return (p - (a + t * ab)).norm();
}

constexpr int kInfluences = 4;
constexpr int kBody = 0, kBellyLegs = 1, kEyesNose = 2;

struct Built {
  std::vector<Vec3> positions, normals;
  std::vector<Vec3i> triangles;
  std::vector<int> triangle_material;
  std::vector<int> joints;     // #V x 4
  std::vector<float> weights;  // #V x 4
};

//! Inverse-distance (power 4) weights to the part's bone segments, the four largest kept and
//! normalised: smooth across joints, crisp in the middle of thin limbs.
void append_part(Built& out, const Part& part, const Skeleton& s) {
  const int base = static_cast<int>(out.positions.size());
  std::vector<Vec3> normals(part.positions.size(), Vec3::Zero());
  for (const Vec3i& t : part.triangles) {
    const Vec3 n = (part.positions[t[1]] - part.positions[t[0]])
                       .cross(part.positions[t[2]] - part.positions[t[0]]);
    for (int k = 0; k < 3; ++k) normals[t[k]] += n;  // area-weighted
  }
  const double eps2 = 1e-4;
  for (std::size_t v = 0; v < part.positions.size(); ++v) {
    out.positions.push_back(part.positions[v]);
    out.normals.push_back(normals[v].normalized());
    std::vector<std::pair<double, int>> w;
    for (int b : part.bones) {
      const double d = segment_distance(part.positions[v], s.head[b], s.tail[b]);
      w.emplace_back(1.0 / ((d * d + eps2) * (d * d + eps2)), b);
    }
    std::sort(w.begin(), w.end(), [](const auto& x, const auto& y) { return x.first > y.first; });
    w.resize(std::min<std::size_t>(w.size(), kInfluences));
    double sum = 0;
    for (const auto& x : w) sum += x.first;
    for (int k = 0; k < kInfluences; ++k) {
      const bool used = k < static_cast<int>(w.size());
      out.joints.push_back(used ? w[k].second : 0);
      out.weights.push_back(used ? static_cast<float>(w[k].first / sum) : 0.0f);
    }
  }
  for (std::size_t t = 0; t < part.triangles.size(); ++t) {
    out.triangles.push_back(part.triangles[t] + Vec3i::Constant(base));
    out.triangle_material.push_back(part.triangle_material[t]);
  }
}

// A material that does not depend on the ring angle.
std::function<int(double)> fixed(int m) {
  return [m](double) { return m; };
}

void add_body(Built& out, const Skeleton& s, int segments) {
  // Body: an elongated superellipsoid along the spine, centre a little below the spine line;
  // the lower band of each ring is the belly colour.
  Part body;
  body.bones = {kHips, kSpine1, kSpine2, kSpine3};
  const double z0 = -0.46, z1 = 0.34;
  auto spine_y = [&](double z) {
    const double u = (z - s.head[kHips].z()) / (s.head[kSpine3].z() - s.head[kHips].z());
    return s.head[kHips].y() + u * (s.head[kSpine3].y() - s.head[kHips].y());
  };
  const int rings = 18;
  std::vector<Section> sec;
  for (int i = 1; i <= rings; ++i) {
    const double u = 0.5 - 0.5 * std::cos(std::numbers::pi * i / (rings + 1));
    const double z = z0 + u * (z1 - z0);
    const double f = std::pow(1.0 - std::pow(std::abs(2 * u - 1), 2.5), 0.4);
    sec.push_back({Vec3(0, spine_y(z) - 0.05, z), (0.095 + 0.02 * u) * f, (0.12 + 0.025 * u) * f});
  }
  add_tube(body, Vec3(0, spine_y(z0) - 0.05, z0), sec, Vec3(0, spine_y(z1) - 0.05, z1),
           Vec3::UnitY(), segments,
           [](double a) { return std::sin(a) < -0.55 ? kBellyLegs : kBody; });
  append_part(out, body, s);
}

void add_neck(Built& out, const Skeleton& s, int segments) {
  Part neck;
  neck.bones = {kSpine3, kNeck, kHead};
  add_tube(neck, Vec3(0, 0.50, 0.19),
           along({{Vec3(0, 0.53, 0.23), 0.07},
                  {Vec3(0, 0.60, 0.28), 0.068},
                  {Vec3(0, 0.67, 0.33), 0.062},
                  {Vec3(0, 0.72, 0.36), 0.058}},
                 2),
           Vec3(0, 0.77, 0.39), Vec3::UnitY(), segments, fixed(kBody));
  append_part(out, neck, s);
}

void add_head(Built& out, const Skeleton& s, int segments) {
  Part head;
  head.bones = {kNeck, kHead};
  add_tube(head, Vec3(0, 0.79, 0.31),
           {{Vec3(0, 0.785, 0.34), 0.06, 0.055},
            {Vec3(0, 0.77, 0.39), 0.085, 0.08},
            {Vec3(0, 0.745, 0.45), 0.08, 0.075},
            {Vec3(0, 0.71, 0.51), 0.055, 0.05},
            {Vec3(0, 0.685, 0.57), 0.042, 0.038},
            {Vec3(0, 0.67, 0.60), 0.03, 0.028}},
           Vec3(0, 0.662, 0.622), Vec3::UnitY(), segments, fixed(kBody));
  append_part(out, head, s);
}

void add_face(Built& out, const Skeleton& s, int segments) {
  Part face;
  face.bones = {kHead};
  for (int side : {-1, 1}) {
    add_sphere(face, Vec3(side * 0.052, 0.78, 0.47), 0.016, segments, kEyesNose);
    // Ears: short cones standing on the skull.
    add_tube(
        face, Vec3(side * 0.045, 0.79, 0.40),
        along({{Vec3(side * 0.047, 0.82, 0.395), 0.03}, {Vec3(side * 0.053, 0.88, 0.385), 0.015}},
              2),
        Vec3(side * 0.056, 0.92, 0.38), Vec3::UnitZ(), segments, fixed(kBody));
  }
  add_sphere(face, Vec3(0, 0.668, 0.612), 0.02, segments, kEyesNose);
  append_part(out, face, s);
}

void add_tail(Built& out, const Skeleton& s, int segments) {
  Part tail;
  tail.bones = {kHips, kTail1, kTail2, kTail3};
  add_tube(tail, Vec3(0, 0.53, -0.33),
           along({{s.head[kTail1], 0.035},
                  {s.head[kTail2], 0.03},
                  {s.head[kTail3], 0.022},
                  {Vec3(0, 0.36, -0.69), 0.014}},
                 3),
           s.tail[kTail3], Vec3::UnitY(), segments, fixed(kBody));
  append_part(out, tail, s);
}

void add_legs(Built& out, const Skeleton& s, int segments) {
  for (int leg = 0; leg < 4; ++leg) {
    Part part;
    const int u = kLegUpper[leg], l = u + 1, f = u + 2;
    part.bones = {s.parent[u], u, l, f};
    const bool hind = leg < 2;
    const Vec3 foot_dir = (s.tail[f] - s.head[f]).normalized();
    add_tube(part, s.head[u] + Vec3(0, 0.07, 0),
             along({{s.head[u] + Vec3(0, 0.035, 0), hind ? 0.058 : 0.05},
                    {s.head[u], hind ? 0.056 : 0.048},
                    {s.head[l], 0.038},
                    {s.head[f], 0.03},
                    {s.tail[f], 0.032}},
                   3),
             s.tail[f] + 0.03 * foot_dir, Vec3::UnitZ(), segments, fixed(kBellyLegs));
    append_part(out, part, s);
  }
}

Built build_mesh(const Skeleton& s, int segments) {
  Built out;
  add_body(out, s, segments);
  add_neck(out, s, segments);
  add_head(out, s, segments);
  add_face(out, s, segments);
  add_tail(out, s, segments);
  add_legs(out, s, segments);
  return out;
}

std::vector<Material> quadruped_materials() {
  std::vector<Material> m(3);
  m[kBody].name = "body";
  m[kBody].base_color_factor = Vec4(0.80, 0.46, 0.20, 1.0);
  m[kBellyLegs].name = "belly_legs";
  m[kBellyLegs].base_color_factor = Vec4(0.93, 0.85, 0.70, 1.0);
  m[kEyesNose].name = "eyes_nose";
  m[kEyesNose].base_color_factor = Vec4(0.04, 0.03, 0.03, 1.0);
  return m;
}

// One primitive per material; vertices on a colour seam are duplicated.
Mesh split_by_material(const Built& mesh, double scale, double dy) {
  Mesh out_mesh;
  out_mesh.name = "quadruped";
  for (int m = 0; m < 3; ++m) {
    Primitive prim;
    prim.material = m;
    prim.influences_per_vertex = kInfluences;
    std::vector<int> remap(mesh.positions.size(), -1);
    for (std::size_t t = 0; t < mesh.triangles.size(); ++t) {
      if (mesh.triangle_material[t] != m) continue;
      Vec3i tri;
      for (int k = 0; k < 3; ++k) {
        const int v = mesh.triangles[t][k];
        if (remap[v] < 0) {
          remap[v] = static_cast<int>(prim.positions.size());
          prim.positions.push_back(scale * mesh.positions[v] + Vec3(0, dy, 0));
          prim.normals.push_back(mesh.normals[v]);
          for (int i = 0; i < kInfluences; ++i) {
            prim.joints.push_back(mesh.joints[v * kInfluences + i]);
            prim.weights.push_back(mesh.weights[v * kInfluences + i]);
          }
        }
        tri[k] = remap[v];
      }
      prim.triangles.push_back(tri);
    }
    out_mesh.primitives.push_back(std::move(prim));
  }
  return out_mesh;
}

// The skeleton's joints (nodes 0..N-1) and the skinned mesh's node after them.
std::vector<Node> quadruped_nodes(const Skeleton& skel) {
  std::vector<Node> nodes;
  for (int j = 0; j < N; ++j) {
    Node n;
    n.name = skel.name[j];
    n.parent = skel.parent[j];
    n.translation = skel.local_offset[j];
    n.rotation = Quat(rot_x(skel.local_pitch[j]));
    nodes.push_back(n);
  }
  for (int j = 0; j < N; ++j)
    if (skel.parent[j] >= 0) nodes[skel.parent[j]].children.push_back(j);
  Node mesh_node;
  mesh_node.name = "quadruped";
  mesh_node.mesh = 0;
  mesh_node.skin = 0;
  nodes.push_back(mesh_node);
  return nodes;
}

// Inverse bind matrices from the rest pose of the skeleton nodes 0..N-1.
Skin bind_skin(const RiggedAsset& asset) {
  Skin skin;
  skin.name = "quadruped_skin";
  skin.skeleton = kHips;
  const std::vector<Mat4> world =
      forward_kinematics(asset, topological_order(asset), rest_state(asset), {});
  for (int j = 0; j < N; ++j) {
    skin.joints.push_back(j);
    skin.inverse_bind.push_back(world[j].inverse());
  }
  return skin;
}

// Rings of a closed cylinder along +y, weights blending from bone0 to bone1 at the joint.
Primitive cylinder_primitive(double length, double radius) {
  Primitive p;
  p.influences_per_vertex = kInfluences;
  const int segments = 12, rings = 9;
  for (int i = 0; i < rings; ++i) {
    const double y = length * i / (rings - 1);
    // Smoothstep blend across the middle third: bone1 takes over around the joint.
    const double u = std::clamp((y / length - 1.0 / 3) * 3, 0.0, 1.0);
    const double w1 = u * u * (3 - 2 * u);
    for (int j = 0; j < segments; ++j) {
      const double a = 2 * std::numbers::pi * j / segments;
      p.positions.emplace_back(radius * std::cos(a), y, -radius * std::sin(a));
      p.joints.insert(p.joints.end(), {0, 1, 0, 0});
      p.weights.insert(p.weights.end(),
                       {static_cast<float>(1 - w1), static_cast<float>(w1), 0.0f, 0.0f});
    }
  }
  const int bottom = static_cast<int>(p.positions.size());
  p.positions.emplace_back(0, 0, 0);
  p.joints.insert(p.joints.end(), {0, 1, 0, 0});
  p.weights.insert(p.weights.end(), {1.0f, 0.0f, 0.0f, 0.0f});
  const int top = bottom + 1;
  p.positions.emplace_back(0, length, 0);
  p.joints.insert(p.joints.end(), {0, 1, 0, 0});
  p.weights.insert(p.weights.end(), {0.0f, 1.0f, 0.0f, 0.0f});
  // Angle runs from +x towards -z, so (ring j, ring j+1, next ring j) is CCW seen from outside.
  auto v = [&](int i, int j) { return i * segments + (j % segments); };
  for (int i = 0; i + 1 < rings; ++i)
    for (int j = 0; j < segments; ++j) {
      p.triangles.emplace_back(v(i, j), v(i, j + 1), v(i + 1, j));
      p.triangles.emplace_back(v(i, j + 1), v(i + 1, j + 1), v(i + 1, j));
    }
  for (int j = 0; j < segments; ++j) {
    p.triangles.emplace_back(bottom, v(0, j + 1), v(0, j));
    p.triangles.emplace_back(top, v(rings - 1, j), v(rings - 1, j + 1));
  }
  std::vector<Vec3> normals(p.positions.size(), Vec3::Zero());
  for (const Vec3i& t : p.triangles) {
    const Vec3 n =
        (p.positions[t[1]] - p.positions[t[0]]).cross(p.positions[t[2]] - p.positions[t[0]]);
    for (int k = 0; k < 3; ++k) normals[t[k]] += n;
  }
  for (Vec3& n : normals) n.normalize();
  p.normals = normals;
  return p;
}

// "bend": bone1 turns 90 degrees about +z over one second.
Clip bend_clip() {
  Clip clip;
  clip.name = "bend";
  AnimationSampler s;
  s.components = 4;
  for (int k = 0; k <= 2; ++k) {
    const Quat q(Eigen::AngleAxisd(std::numbers::pi / 4 * k, Vec3::UnitZ()));
    s.input.push_back(0.5 * k);
    s.output.insert(s.output.end(), {q.x(), q.y(), q.z(), q.w()});
  }
  clip.samplers.push_back(s);
  clip.channels.push_back({1, ChannelPath::Rotation, 0});
  clip.duration = 1.0;
  return clip;
}

}  // namespace

RiggedAsset make_example_quadruped(const QuadrupedOptions& options) {
  if (!(options.body_length > 0) || !std::isfinite(options.body_length))
    throw InvalidInput("example quadruped: body_length must be a positive number of metres");
  if (options.ring_segments < 3)
    throw InvalidInput("example quadruped: ring_segments must be at least 3");
  const Skeleton design = design_skeleton();
  Built mesh = build_mesh(design, options.ring_segments);

  // Scale so that nose tip to tail base is body_length, then drop the feet onto y = 0.
  double min_y = mesh.positions[0].y(), nose_z = mesh.positions[0].z();
  for (const Vec3& p : mesh.positions) {
    min_y = std::min(min_y, p.y());
    nose_z = std::max(nose_z, p.z());
  }
  const double scale = options.body_length / (nose_z - design.head[kTail1].z());
  const double dy = -scale * min_y;
  const Skeleton skel = transformed(design, scale, dy);

  RiggedAsset asset;
  asset.nodes = quadruped_nodes(skel);
  asset.roots = {kHips, N};

  asset.materials = quadruped_materials();
  asset.meshes.push_back(split_by_material(mesh, scale, dy));
  asset.skins.push_back(bind_skin(asset));
  asset.clips = make_clips(design, scale, dy);
  return asset;
}

RiggedAsset make_two_bone_cylinder(double length, double radius) {
  if (!(length > 0) || !(radius > 0))
    throw InvalidInput("two-bone cylinder: length and radius must be positive");
  RiggedAsset asset;
  Node b0, b1, m;
  b0.name = "bone0";
  b0.children = {1};
  b1.name = "bone1";
  b1.parent = 0;
  b1.translation = Vec3(0, length / 2, 0);
  m.name = "cylinder";
  m.mesh = 0;
  m.skin = 0;
  asset.nodes = {b0, b1, m};
  asset.roots = {0, 2};

  Primitive p = cylinder_primitive(length, radius);
  p.material = 0;
  Material mat;
  mat.name = "cylinder";
  mat.base_color_factor = Vec4(0.7, 0.7, 0.75, 1.0);
  asset.materials.push_back(mat);
  Mesh mesh;
  mesh.name = "cylinder";
  mesh.primitives.push_back(std::move(p));
  asset.meshes.push_back(std::move(mesh));

  Skin skin;
  skin.name = "cylinder_skin";
  skin.skeleton = 0;
  skin.joints = {0, 1};
  skin.inverse_bind = {Mat4::Identity(),
                       compose_trs(Vec3(0, -length / 2, 0), Quat::Identity(), Vec3::Ones())};
  asset.skins.push_back(skin);

  asset.clips.push_back(bend_clip());
  return asset;
}

}  // namespace a3syn
