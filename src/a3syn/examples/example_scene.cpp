#include "a3syn/examples/example_scene.h"

#include <cmath>
#include <numbers>

#include "a3syn/core/errors.h"

namespace a3syn {

namespace {

Material make_material(const std::string& name, const Vec4& color) {
  Material m;
  m.name = name;
  m.base_color_factor = color;
  return m;
}

//! A mesh with one material; triangles added through add_tri face the given outward side.
struct Builder {
  TriangleMesh mesh;
  int material = 0;

  Builder(const std::string& name, const Vec4& color) {
    mesh.materials.push_back(make_material(name, color));
  }

  int vertex(const Vec3& p) {
    mesh.vertices.push_back(p);
    return static_cast<int>(mesh.vertices.size()) - 1;
  }
  // Winding is chosen from the known outward direction so that every face is CCW seen from
  // outside, whatever order the caller lists the corners in.
  void tri(int a, int b, int c, const Vec3& outward) {
    const Vec3& pa = mesh.vertices[a];
    const Vec3 n = (mesh.vertices[b] - pa).cross(mesh.vertices[c] - pa);
    if (n.dot(outward) < 0) std::swap(b, c);
    mesh.triangles.emplace_back(a, b, c);
    mesh.triangle_material.push_back(material);
  }
  //! Planar quad a-b-c-d in cyclic order.
  void quad(int a, int b, int c, int d, const Vec3& outward) {
    tri(a, b, c, outward);
    tri(a, c, d, outward);
  }
  void box(const Vec3& lo, const Vec3& hi) {
    int v[8];
    for (int i = 0; i < 8; ++i)
      v[i] = vertex(
          Vec3((i & 1) ? hi.x() : lo.x(), (i & 2) ? hi.y() : lo.y(), (i & 4) ? hi.z() : lo.z()));
    quad(v[0], v[2], v[6], v[4], -Vec3::UnitX());
    quad(v[1], v[3], v[7], v[5], Vec3::UnitX());
    quad(v[0], v[1], v[5], v[4], -Vec3::UnitY());
    quad(v[2], v[3], v[7], v[6], Vec3::UnitY());
    quad(v[0], v[1], v[3], v[2], -Vec3::UnitZ());
    quad(v[4], v[5], v[7], v[6], Vec3::UnitZ());
  }
};

TriangleMesh translated(TriangleMesh m, const Vec3& offset) {
  for (Vec3& v : m.vertices) v += offset;
  return m;
}

}  // namespace

TriangleMesh make_ground(double half_size) {
  if (!(half_size > 0))
    throw InvalidInput("make_ground: half_size must be positive, got " + std::to_string(half_size));
  Builder b("ground", Vec4(0.36, 0.52, 0.25, 1.0));
  // A grid of about 1 m cells rather than one quad: huge triangles are hard on rasterizer
  // clipping and on per-vertex interpolation.
  const int n = std::max(1, static_cast<int>(std::ceil(2 * half_size)));
  const double step = 2 * half_size / n;
  std::vector<int> idx(static_cast<std::size_t>(n + 1) * (n + 1));
  for (int i = 0; i <= n; ++i)
    for (int j = 0; j <= n; ++j)
      idx[i * (n + 1) + j] = b.vertex(Vec3(-half_size + j * step, 0.0, -half_size + i * step));
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j)
      b.quad(idx[i * (n + 1) + j], idx[i * (n + 1) + j + 1], idx[(i + 1) * (n + 1) + j + 1],
             idx[(i + 1) * (n + 1) + j], Vec3::UnitY());
  return b.mesh;
}

TriangleMesh make_box(const Vec3& min, const Vec3& max, const Vec4& color) {
  if (!((max - min).minCoeff() > 0))
    throw InvalidInput("make_box: max must exceed min on every axis");
  Builder b("box", color);
  b.box(min, max);
  return b.mesh;
}

TriangleMesh make_stairs(int steps, double step_height, double step_depth, double width) {
  if (steps < 1 || !(step_height > 0) || !(step_depth > 0) || !(width > 0))
    throw InvalidInput("make_stairs: steps must be >= 1 and sizes positive");
  Builder b("stairs", Vec4(0.62, 0.60, 0.56, 1.0));
  // One closed solid rising along +z from z = 0: a staircase profile in the (z, y) plane
  // extruded along x. Profile vertices per side: the front-bottom corner, each tread's two
  // corners, the bottom points under every riser (so the bottom shares the columns' edges,
  // no T-junctions).
  const double x0 = -width / 2, x1 = width / 2;
  struct Side {
    int bottom_front;
    std::vector<int> tl, tr, bottom;  // per step: tread corners, bottom point under the far edge
  };
  auto make_side = [&](double x) {
    Side s;
    s.bottom_front = b.vertex(Vec3(x, 0, 0));
    for (int i = 0; i < steps; ++i) {
      s.tl.push_back(b.vertex(Vec3(x, (i + 1) * step_height, i * step_depth)));
      s.tr.push_back(b.vertex(Vec3(x, (i + 1) * step_height, (i + 1) * step_depth)));
      s.bottom.push_back(b.vertex(Vec3(x, 0, (i + 1) * step_depth)));
    }
    return s;
  };
  const Side L = make_side(x0), R = make_side(x1);
  for (const auto* s : {&L, &R}) {
    const Vec3 out = s == &L ? Vec3(-Vec3::UnitX()) : Vec3(Vec3::UnitX());
    for (int i = 0; i < steps; ++i) {
      // Column i: bottom-left, bottom-right, top-right, top-left, and the riser's lower corner
      // (the previous tread's far corner) on its left edge; fan from the bottom-right corner.
      const int bl = i == 0 ? s->bottom_front : s->bottom[i - 1];
      const int br = s->bottom[i];
      b.tri(br, s->tr[i], s->tl[i], out);
      if (i == 0) {
        b.tri(br, s->tl[i], bl, out);
      } else {
        b.tri(br, s->tl[i], s->tr[i - 1], out);
        b.tri(br, s->tr[i - 1], bl, out);
      }
    }
  }
  for (int i = 0; i < steps; ++i) {
    // Riser (facing -z), tread (facing +y), bottom strip (facing -y).
    const int rl = i == 0 ? L.bottom_front : L.tr[i - 1],
              rr = i == 0 ? R.bottom_front : R.tr[i - 1];
    b.quad(rl, rr, R.tl[i], L.tl[i], -Vec3::UnitZ());
    b.quad(L.tl[i], R.tl[i], R.tr[i], L.tr[i], Vec3::UnitY());
    const int bl = i == 0 ? L.bottom_front : L.bottom[i - 1],
              brr = i == 0 ? R.bottom_front : R.bottom[i - 1];
    b.quad(bl, brr, R.bottom[i], L.bottom[i], -Vec3::UnitY());
  }
  b.quad(L.bottom[steps - 1], R.bottom[steps - 1], R.tr[steps - 1], L.tr[steps - 1], Vec3::UnitZ());
  return b.mesh;
}

TriangleMesh make_chair() {
  // Seat 0.45 m high, centred on the origin, backrest on the -z side (a chair facing +z).
  Builder b("chair", Vec4(0.55, 0.35, 0.20, 1.0));
  const double seat_h = 0.45, seat_t = 0.05, half = 0.225, leg = 0.04, back_h = 0.45, back_t = 0.04;
  b.box(Vec3(-half, seat_h - seat_t, -half), Vec3(half, seat_h, half));
  b.box(Vec3(-half, seat_h, -half), Vec3(half, seat_h + back_h, -half + back_t));
  for (int sx : {-1, 1})
    for (int sz : {-1, 1}) {
      const double cx = sx * (half - leg / 2), cz = sz * (half - leg / 2);
      b.box(Vec3(cx - leg / 2, 0, cz - leg / 2), Vec3(cx + leg / 2, seat_h - seat_t, cz + leg / 2));
    }
  return b.mesh;
}

TriangleMesh make_fence(double length) {
  if (!(length > 0)) throw InvalidInput("make_fence: length must be positive");
  // Along x, centred on the origin: posts about every metre, two rails through them.
  Builder b("fence", Vec4(0.50, 0.36, 0.22, 1.0));
  const double post = 0.08, post_h = 1.0, rail_t = 0.04, rail_h = 0.10;
  const int spans = std::max(1, static_cast<int>(std::round(length)));
  for (int i = 0; i <= spans; ++i) {
    const double x = -length / 2 + i * length / spans;
    b.box(Vec3(x - post / 2, 0, -post / 2), Vec3(x + post / 2, post_h, post / 2));
  }
  for (double y : {0.35, 0.75})
    b.box(Vec3(-length / 2 - post / 2, y - rail_h / 2, -rail_t / 2),
          Vec3(length / 2 + post / 2, y + rail_h / 2, rail_t / 2));
  return b.mesh;
}

TriangleMesh make_tree_trunk(double height, double radius) {
  if (!(height > 0) || !(radius > 0))
    throw InvalidInput("make_tree_trunk: height and radius must be positive");
  Builder b("bark", Vec4(0.40, 0.27, 0.16, 1.0));
  const int segments = 24;
  std::vector<int> lo, hi;
  for (int k = 0; k < segments; ++k) {
    const double a = 2 * std::numbers::pi * k / segments;
    lo.push_back(b.vertex(Vec3(radius * std::cos(a), 0, radius * std::sin(a))));
    hi.push_back(b.vertex(Vec3(radius * std::cos(a), height, radius * std::sin(a))));
  }
  const int c_lo = b.vertex(Vec3(0, 0, 0)), c_hi = b.vertex(Vec3(0, height, 0));
  for (int k = 0; k < segments; ++k) {
    const int k1 = (k + 1) % segments;
    const double a = 2 * std::numbers::pi * (k + 0.5) / segments;
    b.quad(lo[k], lo[k1], hi[k1], hi[k], Vec3(std::cos(a), 0, std::sin(a)));
    b.tri(c_lo, lo[k], lo[k1], -Vec3::UnitY());
    b.tri(c_hi, hi[k], hi[k1], Vec3::UnitY());
  }
  return b.mesh;
}

std::vector<std::string> example_scene_names() {
  return {"meadow", "stairs", "box", "chair", "fence", "tree"};
}

TriangleMesh make_example_scene(const std::string& name) {
  // Props stand in front of the origin (+z, where the example quadruped faces).
  TriangleMesh scene = make_ground();
  if (name == "meadow") return scene;
  if (name == "stairs")
    append_mesh(scene, translated(make_stairs(), Vec3(0, 0, 0.6)));
  else if (name == "box")
    append_mesh(scene,
                make_box(Vec3(-0.3, 0, 0.6), Vec3(0.3, 0.4, 1.2), Vec4(0.70, 0.55, 0.35, 1.0)));
  else if (name == "chair")
    append_mesh(scene, translated(make_chair(), Vec3(0, 0, 0.9)));
  else if (name == "fence")
    append_mesh(scene, translated(make_fence(), Vec3(0, 0, 0.8)));
  else if (name == "tree")
    append_mesh(scene, translated(make_tree_trunk(), Vec3(0, 0, 1.0)));
  else {
    std::string names;
    for (const std::string& n : example_scene_names()) names += (names.empty() ? "" : ", ") + n;
    throw InvalidInput("unknown example scene '" + name + "' (known: " + names + ")");
  }
  return scene;
}

}  // namespace a3syn
