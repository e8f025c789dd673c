#include "a3syn/asset/triangle_mesh.h"

namespace a3syn {

void append_mesh(TriangleMesh& a, const TriangleMesh& b) {
  const int v0 = static_cast<int>(a.vertices.size());
  const int m0 = static_cast<int>(a.materials.size());
  const int t0 = static_cast<int>(a.textures.size());
  const bool a_uvs = !a.uvs.empty() || a.vertices.empty();
  const bool a_colors = !a.colors.empty() || a.vertices.empty();
  if (!b.uvs.empty() && !a_uvs) a.uvs.resize(a.vertices.size(), Vec2::Zero());
  if (!b.colors.empty() && !a_colors) a.colors.resize(a.vertices.size(), Vec4::Ones());
  a.vertices.insert(a.vertices.end(), b.vertices.begin(), b.vertices.end());
  if (!b.uvs.empty())
    a.uvs.insert(a.uvs.end(), b.uvs.begin(), b.uvs.end());
  else if (!a.uvs.empty())
    a.uvs.resize(a.vertices.size(), Vec2::Zero());
  if (!b.colors.empty())
    a.colors.insert(a.colors.end(), b.colors.begin(), b.colors.end());
  else if (!a.colors.empty())
    a.colors.resize(a.vertices.size(), Vec4::Ones());
  for (const Vec3i& t : b.triangles) a.triangles.push_back(t + Vec3i::Constant(v0));
  for (int m : b.triangle_material) a.triangle_material.push_back(m < 0 ? -1 : m + m0);
  for (Material m : b.materials) {
    if (m.base_color_texture >= 0) m.base_color_texture += t0;
    a.materials.push_back(m);
  }
  a.textures.insert(a.textures.end(), b.textures.begin(), b.textures.end());
}

}  // namespace a3syn
