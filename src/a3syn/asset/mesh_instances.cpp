#include "a3syn/asset/mesh_instances.h"

#include <string>

#include "a3syn/core/errors.h"

namespace a3syn {

std::vector<MeshInstance> mesh_instances(const RiggedAsset& asset) {
  std::vector<MeshInstance> out;
  std::size_t next = 0;
  for (std::size_t ni = 0; ni < asset.nodes.size(); ++ni) {
    const int m = asset.nodes[ni].mesh;
    if (m < 0) continue;
    if (m >= static_cast<int>(asset.meshes.size()))
      throw InvalidInput("node " + std::to_string(ni) + " names mesh " + std::to_string(m) +
                         " that does not exist");
    MeshInstance inst;
    inst.node = static_cast<int>(ni);
    inst.mesh = m;
    inst.first_vertex = next;
    for (const Primitive& p : asset.meshes[m].primitives) inst.vertex_count += p.positions.size();
    next += inst.vertex_count;
    out.push_back(inst);
  }
  return out;
}

}  // namespace a3syn
