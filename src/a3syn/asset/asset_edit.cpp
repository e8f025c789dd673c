#include "a3syn/asset/asset_edit.h"

#include <map>

namespace a3syn {

RiggedAsset asset_from_triangle_mesh(const TriangleMesh& mesh, const std::string& name) {
  RiggedAsset a;
  a.materials = mesh.materials;
  a.textures = mesh.textures;
  Mesh m;
  m.name = name;
  // One primitive per material; vertices are re-indexed per primitive.
  std::map<int, std::vector<int>> by_material;
  for (std::size_t f = 0; f < mesh.triangles.size(); ++f)
    by_material[f < mesh.triangle_material.size() ? mesh.triangle_material[f] : -1].push_back(
        static_cast<int>(f));
  for (const auto& [material, faces] : by_material) {
    Primitive p;
    p.material = material;
    std::map<int, int> remap;
    const bool has_uv = mesh.uvs.size() == mesh.vertices.size();
    const bool has_color = mesh.colors.size() == mesh.vertices.size();
    if (has_uv) p.texcoords.emplace_back();
    for (int f : faces) {
      Vec3i t;
      for (int k = 0; k < 3; ++k) {
        const int v = mesh.triangles[f][k];
        auto [it, fresh] = remap.try_emplace(v, static_cast<int>(p.positions.size()));
        if (fresh) {
          p.positions.push_back(mesh.vertices[v]);
          if (has_uv) p.texcoords[0].push_back(mesh.uvs[v]);
          if (has_color) p.colors.push_back(mesh.colors[v]);
        }
        t[k] = it->second;
      }
      p.triangles.push_back(t);
    }
    m.primitives.push_back(std::move(p));
  }
  a.meshes.push_back(std::move(m));
  Node n;
  n.name = name;
  n.mesh = 0;
  a.nodes.push_back(n);
  a.roots = {0};
  return a;
}

void merge_assets(RiggedAsset& a, const RiggedAsset& b) {
  const int n0 = static_cast<int>(a.nodes.size());
  const int m0 = static_cast<int>(a.meshes.size());
  const int s0 = static_cast<int>(a.skins.size());
  const int mat0 = static_cast<int>(a.materials.size());
  const int t0 = static_cast<int>(a.textures.size());
  for (Node n : b.nodes) {
    if (n.parent >= 0) n.parent += n0;
    for (int& c : n.children) c += n0;
    if (n.mesh >= 0) n.mesh += m0;
    if (n.skin >= 0) n.skin += s0;
    a.nodes.push_back(std::move(n));
  }
  for (Mesh m : b.meshes) {
    for (Primitive& p : m.primitives)
      if (p.material >= 0) p.material += mat0;
    a.meshes.push_back(std::move(m));
  }
  for (Skin s : b.skins) {
    for (int& j : s.joints) j += n0;
    if (s.skeleton >= 0) s.skeleton += n0;
    a.skins.push_back(std::move(s));
  }
  for (Material m : b.materials) {
    if (m.base_color_texture >= 0) m.base_color_texture += t0;
    a.materials.push_back(m);
  }
  a.textures.insert(a.textures.end(), b.textures.begin(), b.textures.end());
  for (Clip c : b.clips) {
    for (AnimationChannel& ch : c.channels) ch.node += n0;
    a.clips.push_back(std::move(c));
  }
  for (int r : b.roots) a.roots.push_back(r + n0);
  a.warnings.insert(a.warnings.end(), b.warnings.begin(), b.warnings.end());
  // File-level facts a lacks come from b (a scene built in code has no credit of its own).
  for (auto [to, from] : {std::pair{&a.copyright, &b.copyright},
                          {&a.generator, &b.generator},
                          {&a.scene_name, &b.scene_name},
                          {&a.asset_extras, &b.asset_extras},
                          {&a.scene_extras, &b.scene_extras}})
    if (to->empty()) *to = *from;
}

void add_root_transform(RiggedAsset& asset, const Mat4& transform, const std::string& name) {
  Node root;
  root.name = name;
  const Eigen::Affine3d T(transform);
  Mat3 R, S;
  T.computeRotationScaling(&R, &S);
  root.translation = transform.topRightCorner<3, 1>();
  root.rotation = Quat(R);
  root.scale = S.diagonal();
  if (!S.isDiagonal(1e-9)) {
    root.has_matrix = true;
    root.matrix = transform;
  }
  const int id = static_cast<int>(asset.nodes.size());
  root.children = asset.roots;
  for (int r : asset.roots) asset.nodes[r].parent = id;
  asset.nodes.push_back(root);
  asset.roots = {id};
}

}  // namespace a3syn
