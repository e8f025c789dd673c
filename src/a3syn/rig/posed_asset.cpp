#include "a3syn/rig/posed_asset.h"

#include <nlohmann/json.hpp>
#include <set>

namespace a3syn {

std::vector<int> skin_joint_nodes(const RiggedAsset& asset) {
  std::vector<int> out;
  std::set<int> seen;
  for (const Skin& s : asset.skins)
    for (int j : s.joints)
      if (seen.insert(j).second) out.push_back(j);
  return out;
}

nlohmann::json posed_reference_json(const RiggedAsset& asset, const SkinningData& data,
                                    const std::vector<Vec3>& vertices,
                                    const std::vector<Mat4>& world) {
  nlohmann::json meshes = nlohmann::json::array();
  for (const auto& inst : data.instances) {
    nlohmann::json verts = nlohmann::json::array();
    for (std::size_t v = 0; v < inst.vertex_count; ++v) {
      const Vec3& p = vertices[inst.first_vertex + v];
      verts.push_back({p.x(), p.y(), p.z()});
    }
    meshes.push_back({{"node", inst.node},
                      {"name", asset.nodes[inst.node].name},
                      {"count", inst.vertex_count},
                      {"vertices", std::move(verts)}});
  }
  nlohmann::json joints = nlohmann::json::array();
  for (int j : skin_joint_nodes(asset)) {
    const Vec3 p = world[j].topRightCorner<3, 1>();
    joints.push_back(
        {{"node", j}, {"name", asset.nodes[j].name}, {"position", {p.x(), p.y(), p.z()}}});
  }
  return {{"meshes", std::move(meshes)}, {"joints", std::move(joints)}};
}

TriangleMesh posed_triangle_mesh(const RiggedAsset& asset, const SkinningData& data,
                                 const std::vector<Vec3>& vertices) {
  TriangleMesh m;
  m.vertices = vertices;
  m.uvs = data.uvs;
  m.triangles = data.triangles;
  m.triangle_material = data.triangle_material;
  m.materials = asset.materials;
  m.textures = asset.textures;
  return m;
}

}  // namespace a3syn
