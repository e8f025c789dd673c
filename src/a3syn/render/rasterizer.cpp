#include "a3syn/render/rasterizer.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <string>

#include "a3syn/core/errors.h"
#include "a3syn/core/parallel.h"

namespace a3syn {
namespace {

constexpr std::uint32_t kNone = std::numeric_limits<std::uint32_t>::max();
constexpr int kBandRows = 16;
constexpr std::size_t kSetupChunk =
    1024;  // triangles per setup task (fixed: keeps draw order deterministic)

struct ScreenVertex {
  double x = 0, y = 0;  // image position
  double w = 0;         // 1 / depth; <= 0 when the vertex is not in front of the near plane
};

// A triangle ready to scan: edge functions E_i = ea*x + eb*y + ec, >= 0 inside, and the
// plane of 1/depth over the image.
struct Setup {
  double ea[3], eb[3], ec[3];
  double inv_ea[3];  // 1 / ea (0 where ea is 0), for the span of a row
  bool tie[3];       // whether E_i == 0 counts as inside
  double wa, wb, wc;
  int x0, x1, y0, y1;  // inclusive pixel box
  std::uint32_t id;    // triangle index over all meshes
};

struct Corner {
  double x, y, w;
  std::uint64_t key;  // vertex identity: shared vertices give the same edge evaluation
};

// Adds the triangle (a, b, c) to out when it covers a pixel centre of the image.
// Only pixels in win (inside the width x height image) are drawn.
void setup_triangle(const Corner (&c)[3], std::uint32_t id, int width, int height,
                    const PixelWindow& win, std::vector<Setup>& out) {
  const double minx = std::min({c[0].x, c[1].x, c[2].x}), maxx = std::max({c[0].x, c[1].x, c[2].x});
  const double miny = std::min({c[0].y, c[1].y, c[2].y}), maxy = std::max({c[0].y, c[1].y, c[2].y});
  // Pixel x covers centre x + 0.5; clamp in double before converting (clipped vertices can
  // project very far away).
  const double fx0 = std::ceil(std::clamp(minx - 0.5, -1.0, width + 1.0));
  const double fx1 = std::floor(std::clamp(maxx - 0.5, -1.0, width + 1.0));
  const double fy0 = std::ceil(std::clamp(miny - 0.5, -1.0, height + 1.0));
  const double fy1 = std::floor(std::clamp(maxy - 0.5, -1.0, height + 1.0));
  Setup s;
  s.x0 = std::max(win.x0, static_cast<int>(fx0));
  s.x1 = std::min(win.x1, static_cast<int>(fx1));
  s.y0 = std::max(win.y0, static_cast<int>(fy0));
  s.y1 = std::min(win.y1, static_cast<int>(fy1));
  if (s.x0 > s.x1 || s.y0 > s.y1) return;
  double sign[3];
  for (int i = 0; i < 3; ++i) {
    // Edge i is opposite corner i, from a to b; evaluated with the smaller key first so both
    // triangles sharing the edge compute bit-identical values (up to an exact sign flip).
    const Corner* a = &c[(i + 1) % 3];
    const Corner* b = &c[(i + 2) % 3];
    sign[i] = 1.0;
    if (a->key > b->key) {
      std::swap(a, b);
      sign[i] = -1.0;
    }
    s.ea[i] = a->y - b->y;
    s.eb[i] = b->x - a->x;
    s.ec[i] = -(s.ea[i] * a->x + s.eb[i] * a->y);
  }
  // Twice the signed area, from edge 0 at corner 0, in the uncanonicalised orientation.
  const double area = sign[0] * (s.ea[0] * c[0].x + s.eb[0] * c[0].y + s.ec[0]);
  if (!(area != 0) || !std::isfinite(area)) return;  // degenerate in the image: covers no centre
  const double orient = area > 0 ? 1.0 : -1.0;
  for (int i = 0; i < 3; ++i) {
    const double f = sign[i] * orient;
    s.ea[i] *= f;
    s.eb[i] *= f;
    s.ec[i] *= f;
    // Exactly one of the two triangles on either side of an edge gets the tie.
    s.tie[i] = s.ea[i] > 0 || (s.ea[i] == 0 && s.eb[i] > 0);
    s.inv_ea[i] = s.ea[i] != 0 ? 1.0 / s.ea[i] : 0.0;
  }
  // 1/depth = sum_i E_i(p) w_i / |area|, linear in the image.
  const double inv = 1.0 / std::abs(area);
  s.wa = (s.ea[0] * c[0].w + s.ea[1] * c[1].w + s.ea[2] * c[2].w) * inv;
  s.wb = (s.eb[0] * c[0].w + s.eb[1] * c[1].w + s.eb[2] * c[2].w) * inv;
  s.wc = (s.ec[0] * c[0].w + s.ec[1] * c[1].w + s.ec[2] * c[2].w) * inv;
  s.id = id;
  out.push_back(s);
}

ScreenVertex to_screen(const Camera& cam, const Vec3& p) {
  const double d = -p.z();
  ScreenVertex s;
  if (d > cam.near) {
    s.w = 1.0 / d;
    const Vec2 u = image_point(cam, p.x() * s.w, p.y() * s.w);
    s.x = u.x();
    s.y = u.y();
  }
  return s;
}

// Clips triangle (camera-space p) against depth >= near and sets up the fan of pieces.
void setup_clipped(const Camera& cam, const PixelWindow& win, const Vec3 (&p)[3],
                   const std::uint64_t (&key)[3], std::uint64_t fresh_key, std::uint32_t id,
                   std::vector<Setup>& out) {
  Corner poly[4];
  int n = 0;
  for (int i = 0; i < 3; ++i) {
    const Vec3& a = p[i];
    const Vec3& b = p[(i + 1) % 3];
    const double da = -a.z(), db = -b.z();
    const bool ina = da > cam.near, inb = db > cam.near;
    if (ina) {
      const ScreenVertex s = to_screen(cam, a);
      poly[n++] = {s.x, s.y, s.w, key[i]};
    }
    if (ina != inb) {
      const double t = (cam.near - da) / (db - da);
      Vec3 q = a + t * (b - a);
      q.z() = -cam.near;
      const double w = 1.0 / cam.near;
      const Vec2 u = image_point(cam, q.x() * w, q.y() * w);
      poly[n++] = {u.x(), u.y(), w, fresh_key + i};
    }
  }
  for (int k = 1; k + 1 < n; ++k) {
    const Corner tri[3] = {poly[0], poly[k], poly[k + 1]};
    setup_triangle(tri, id, cam.width, cam.height, win, out);
  }
}

void validate(const std::vector<const TriangleMesh*>& meshes, const Camera& camera) {
  if (camera.width <= 0 || camera.height <= 0)
    throw InvalidInput("render size must be positive, got " + std::to_string(camera.width) + "x" +
                       std::to_string(camera.height));
  if (static_cast<double>(camera.width) * camera.height > 1 << 28)
    throw InvalidInput("render size " + std::to_string(camera.width) + "x" +
                       std::to_string(camera.height) + " is too large");
  if (!(camera.fx > 0 && camera.fy > 0) || !std::isfinite(camera.fx) || !std::isfinite(camera.fy))
    throw InvalidInput("camera focal lengths must be positive and finite");
  if (!(camera.near > 0)) throw InvalidInput("camera near plane must be positive");
  if (!camera.R.allFinite() || !camera.t.allFinite())
    throw InvalidInput("camera pose is not finite");
  std::size_t total = 0;
  for (std::size_t m = 0; m < meshes.size(); ++m) {
    if (!meshes[m]) throw InvalidInput("mesh " + std::to_string(m) + " is null");
    const TriangleMesh& mesh = *meshes[m];
    const int nv = static_cast<int>(mesh.vertices.size());
    for (std::size_t t = 0; t < mesh.triangles.size(); ++t) {
      const Vec3i& f = mesh.triangles[t];
      if (f.minCoeff() < 0 || f.maxCoeff() >= nv)
        throw InvalidInput("mesh " + std::to_string(m) + " triangle " + std::to_string(t) +
                           " has a vertex index out of range (mesh has " + std::to_string(nv) +
                           " vertices)");
    }
    total += mesh.triangles.size();
  }
  if (total == 0) throw InvalidInput("nothing to render: the meshes have no triangles");
  if (total >= kNone) throw InvalidInput("too many triangles to render");
}

}  // namespace

bool ray_barycentrics(const TriangleMesh& mesh, int tri, const Camera& camera, double u, double v,
                      Vec3& bary, double* depth) {
  const Vec3i& f = mesh.triangles[tri];
  // In camera space the ray is o = 0, d = (x, y, -1): its parameter is the depth.
  const Vec3 d = camera_ray(camera, u, v);
  const Vec3 a = camera.to_camera(mesh.vertices[f[0]]);
  const Vec3 e1 = camera.to_camera(mesh.vertices[f[1]]) - a;
  const Vec3 e2 = camera.to_camera(mesh.vertices[f[2]]) - a;
  const Vec3 pv = d.cross(e2);
  const double det = e1.dot(pv);
  if (det == 0 || !std::isfinite(det)) return false;
  const double inv = 1.0 / det;
  const Vec3 tv = -a;
  const double b1 = tv.dot(pv) * inv;
  const Vec3 qv = tv.cross(e1);
  const double b2 = d.dot(qv) * inv;
  bary = Vec3(1.0 - b1 - b2, b1, b2);
  if (depth) *depth = e2.dot(qv) * inv;
  return true;
}

// Over 80 lines on purpose: the hot loop (triangle setup, binning into row bands, the
// per-band depth test) reads clearer whole than split across helpers sharing its buffers.
RasterBuffers rasterize(const std::vector<const TriangleMesh*>& meshes, const Camera& camera,
                        const RasterOptions& options) {
  validate(meshes, camera);
  const int W = camera.width, H = camera.height;
  // The full image, or the part of the window inside it: setup clamps each triangle's pixel
  // box to the image as always, then to the window, so a triangle covers the same pixels
  // inside the window as without one.
  PixelWindow win{0, 0, W - 1, H - 1};
  if (options.window) {
    win.x0 = std::max(win.x0, options.window->x0);
    win.y0 = std::max(win.y0, options.window->y0);
    win.x1 = std::min(win.x1, options.window->x1);
    win.y1 = std::min(win.y1, options.window->y1);
  }

  // Flat global numbering of vertices and triangles over the meshes.
  std::vector<std::size_t> vertex_offset(meshes.size() + 1, 0),
      triangle_offset(meshes.size() + 1, 0);
  for (std::size_t m = 0; m < meshes.size(); ++m) {
    vertex_offset[m + 1] = vertex_offset[m] + meshes[m]->vertices.size();
    triangle_offset[m + 1] = triangle_offset[m] + meshes[m]->triangles.size();
  }
  const std::size_t nv = vertex_offset.back(), nt = triangle_offset.back();
  auto mesh_of_triangle = [&](std::size_t g) {
    return static_cast<std::size_t>(
        std::upper_bound(triangle_offset.begin(), triangle_offset.end(), g) -
        triangle_offset.begin() - 1);
  };
  auto mesh_of_vertex = [&](std::size_t g) {
    return static_cast<std::size_t>(
        std::upper_bound(vertex_offset.begin(), vertex_offset.end(), g) - vertex_offset.begin() -
        1);
  };

  // 1. Vertices to the image.
  std::vector<ScreenVertex> screen(nv);
  std::vector<char> bad(nv > 0 ? (nv + 4095) / 4096 : 0, 0);
  parallel_for(
      nv,
      [&](std::size_t b, std::size_t e) {
        std::size_t m = mesh_of_vertex(b);
        for (std::size_t g = b; g < e; ++g) {
          while (g >= vertex_offset[m + 1]) ++m;
          const Vec3& x = meshes[m]->vertices[g - vertex_offset[m]];
          if (!x.allFinite()) bad[g / 4096] = 1;
          screen[g] = to_screen(camera, camera.to_camera(x));
        }
      },
      4096);
  for (std::size_t i = 0; i < bad.size(); ++i)
    if (bad[i]) throw InvalidInput("a mesh has non-finite vertex positions");

  // 2. Triangle setup in fixed chunks, each into its own list (so the order is the triangle order).
  const std::size_t nchunks = (nt + kSetupChunk - 1) / kSetupChunk;
  std::vector<std::vector<Setup>> chunks(nchunks);
  parallel_for(nchunks, [&](std::size_t cb, std::size_t ce) {
    for (std::size_t ci = cb; ci < ce; ++ci) {
      std::vector<Setup>& out = chunks[ci];
      const std::size_t tb = ci * kSetupChunk, te = std::min(nt, tb + kSetupChunk);
      out.reserve(te - tb);
      std::size_t m = mesh_of_triangle(tb);
      for (std::size_t g = tb; g < te; ++g) {
        while (g >= triangle_offset[m + 1]) ++m;
        const Vec3i& f = meshes[m]->triangles[g - triangle_offset[m]];
        const std::size_t v0 = vertex_offset[m];
        const std::uint64_t key[3] = {v0 + f[0], v0 + f[1], v0 + f[2]};
        const ScreenVertex* s[3] = {&screen[key[0]], &screen[key[1]], &screen[key[2]]};
        const int front = (s[0]->w > 0) + (s[1]->w > 0) + (s[2]->w > 0);
        if (front == 0) continue;
        if (front == 3) {
          const Corner c[3] = {{s[0]->x, s[0]->y, s[0]->w, key[0]},
                               {s[1]->x, s[1]->y, s[1]->w, key[1]},
                               {s[2]->x, s[2]->y, s[2]->w, key[2]}};
          setup_triangle(c, static_cast<std::uint32_t>(g), W, H, win, out);
        } else {
          const Vec3 p[3] = {camera.to_camera(meshes[m]->vertices[f[0]]),
                             camera.to_camera(meshes[m]->vertices[f[1]]),
                             camera.to_camera(meshes[m]->vertices[f[2]])};
          setup_clipped(camera, win, p, key, nv + 3 * static_cast<std::uint64_t>(g),
                        static_cast<std::uint32_t>(g), out);
        }
      }
    }
  });

  // 3. Bin into bands of rows.
  const int nbands = (H + kBandRows - 1) / kBandRows;
  std::vector<std::vector<const Setup*>> bins(nbands);
  for (const auto& chunk : chunks)
    for (const Setup& s : chunk)
      for (int b = s.y0 / kBandRows; b <= s.y1 / kBandRows; ++b) bins[b].push_back(&s);

  // 4. Scan each band with its own small z-buffer, then resolve it into the output.
  RasterBuffers out;
  out.width = W;
  out.height = H;
  out.depth.assign(out.pixel_count(), std::numeric_limits<float>::infinity());
  out.mesh_id.assign(out.pixel_count(), -1);
  out.triangle_id.assign(out.pixel_count(), -1);
  if (options.barycentrics) out.bary.assign(out.pixel_count(), Vec2f::Zero());
  parallel_for(static_cast<std::size_t>(nbands), [&](std::size_t bb, std::size_t be) {
    std::vector<double> wbuf(static_cast<std::size_t>(kBandRows) * W);
    std::vector<std::uint32_t> ibuf(wbuf.size());
    for (std::size_t band = bb; band < be; ++band) {
      const int r0 = static_cast<int>(band) * kBandRows, r1 = std::min(H, r0 + kBandRows);
      std::fill(wbuf.begin(), wbuf.end(), 0.0);
      std::fill(ibuf.begin(), ibuf.end(), kNone);
      for (const Setup* sp : bins[band]) {
        const Setup& s = *sp;
        const int ya = std::max(s.y0, r0), yb = std::min(s.y1, r1 - 1);
        for (int y = ya; y <= yb; ++y) {
          const double py = y + 0.5;
          const double r[3] = {s.eb[0] * py + s.ec[0], s.eb[1] * py + s.ec[1],
                               s.eb[2] * py + s.ec[2]};
          // Span of the row inside all three half-planes, rounded outwards (floor of the start,
          // ceil of the end); the exact test below decides the ends.
          double lo = s.x0, hi = s.x1;
          bool empty = false;
          for (int i = 0; i < 3; ++i) {
            if (s.ea[i] > 0)
              lo = std::max(lo, std::floor(-r[i] * s.inv_ea[i] - 0.5));
            else if (s.ea[i] < 0)
              hi = std::min(hi, std::ceil(-r[i] * s.inv_ea[i] - 0.5));
            else if (r[i] < 0 || (r[i] == 0 && !s.tie[i]))
              empty = true;
          }
          if (empty || !(lo <= hi)) continue;
          int xa = static_cast<int>(lo), xb = static_cast<int>(hi);
          // Each edge function is monotone in x (rounding is monotone), so the pixels that
          // pass the exact test form one run: find its ends exactly, then fill it untested.
          auto inside = [&](int x) {
            const double px = x + 0.5;
            const double e0 = s.ea[0] * px + r[0], e1 = s.ea[1] * px + r[1],
                         e2 = s.ea[2] * px + r[2];
            return (e0 > 0 || (e0 == 0 && s.tie[0])) && (e1 > 0 || (e1 == 0 && s.tie[1])) &&
                   (e2 > 0 || (e2 == 0 && s.tie[2]));
          };
          while (xa <= xb && !inside(xa)) ++xa;
          while (xb >= xa && !inside(xb)) --xb;
          if (xa > xb) continue;
          const double rw = s.wb * py + s.wc;
          double* wrow = &wbuf[static_cast<std::size_t>(y - r0) * W];
          std::uint32_t* irow = &ibuf[static_cast<std::size_t>(y - r0) * W];
          const std::uint32_t id = s.id;
          for (int x = xa; x <= xb; ++x) {
            const double w = s.wa * (x + 0.5) + rw;
            const bool nearer = w > wrow[x];
            wrow[x] = nearer ? w : wrow[x];
            irow[x] = nearer ? id : irow[x];
          }
        }
      }
      for (int y = r0; y < r1; ++y)
        for (int x = 0; x < W; ++x) {
          const std::size_t li = static_cast<std::size_t>(y - r0) * W + x;
          const std::uint32_t g = ibuf[li];
          if (g == kNone) continue;
          const std::size_t i = out.index(x, y);
          const std::size_t m = mesh_of_triangle(g);
          out.mesh_id[i] = static_cast<int>(m);
          out.triangle_id[i] = static_cast<int>(g - triangle_offset[m]);
          out.depth[i] = static_cast<float>(1.0 / wbuf[li]);
          if (options.barycentrics) {
            Vec3 b;
            if (ray_barycentrics(*meshes[m], out.triangle_id[i], camera, x + 0.5, y + 0.5, b))
              out.bary[i] = Vec2f(static_cast<float>(b[1]), static_cast<float>(b[2]));
          }
        }
    }
  });
  return out;
}

}  // namespace a3syn
