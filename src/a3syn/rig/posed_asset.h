#pragma once
// A posed asset in the forms the outside wants: the reference JSON of shared/reference
// (meshes by node index, vertices in accessor order, joints by node index) and a flat
// TriangleMesh with materials for rendering and scene tests.
#include <nlohmann/json_fwd.hpp>
#include <vector>

#include "a3syn/asset/triangle_mesh.h"
#include "a3syn/rig/lbs.h"

namespace a3syn {

//! Unique skin joint nodes in skin order (first skin first), the joints of the reference JSON.
std::vector<int> skin_joint_nodes(const RiggedAsset& asset);

//! {"meshes": [{"node", "name", "count", "vertices"}], "joints": [{"node", "name", "position"}]}
//! \param vertices #V from skin_asset; \param world node world matrices (same pose, global applied)
nlohmann::json posed_reference_json(const RiggedAsset& asset, const SkinningData& data,
                                    const std::vector<Vec3>& vertices,
                                    const std::vector<Mat4>& world);

//! Posed vertices with the asset's triangles, uvs and materials (textures copied).
TriangleMesh posed_triangle_mesh(const RiggedAsset& asset, const SkinningData& data,
                                 const std::vector<Vec3>& vertices);

}  // namespace a3syn
