#include "a3syn/scene/scene_mesh.h"

#include <algorithm>

#include "a3syn/asset/load.h"
#include "a3syn/core/errors.h"
#include "a3syn/rig/posed_mesh.h"

namespace a3syn {

TriangleMesh scene_mesh_from_asset(const RiggedAsset& asset) {
  return posed_mesh(asset, rest_state(asset));
}

std::size_t clean_scene_mesh(TriangleMesh& mesh, const std::string& what) {
  if (mesh.triangles.empty()) throw InvalidInput(what + ": the scene has no triangles");
  const int n = static_cast<int>(mesh.vertices.size());
  for (std::size_t t = 0; t < mesh.triangles.size(); ++t)
    for (int k = 0; k < 3; ++k)
      if (mesh.triangles[t][k] < 0 || mesh.triangles[t][k] >= n)
        throw InvalidInput(what + ": triangle " + std::to_string(t) + " has vertex index " +
                           std::to_string(mesh.triangles[t][k]) + " outside [0, " +
                           std::to_string(n) + ")");
  for (std::size_t v = 0; v < mesh.vertices.size(); ++v)
    if (!mesh.vertices[v].allFinite())
      throw InvalidInput(what + ": vertex " + std::to_string(v) + " is not finite (NaN or inf)");
  std::size_t kept = 0, removed = 0;
  const bool has_material = mesh.triangle_material.size() == mesh.triangles.size();
  for (std::size_t t = 0; t < mesh.triangles.size(); ++t) {
    const Vec3i f = mesh.triangles[t];
    const Vec3& a = mesh.vertices[static_cast<std::size_t>(f[0])];
    const Vec3& b = mesh.vertices[static_cast<std::size_t>(f[1])];
    const Vec3& c = mesh.vertices[static_cast<std::size_t>(f[2])];
    const double longest2 =
        std::max({(b - a).squaredNorm(), (c - b).squaredNorm(), (a - c).squaredNorm()});
    // Twice the area against the longest edge squared: 1e-12 keeps slivers, drops lines.
    if (!((b - a).cross(c - a).norm() > 1e-12 * longest2)) {
      ++removed;
      continue;
    }
    mesh.triangles[kept] = f;
    if (has_material) mesh.triangle_material[kept] = mesh.triangle_material[t];
    ++kept;
  }
  mesh.triangles.resize(kept);
  if (has_material) mesh.triangle_material.resize(kept);
  if (kept == 0)
    throw InvalidInput(what + ": all " + std::to_string(removed) +
                       " triangles are degenerate (zero area)");
  return removed;
}

TriangleMesh load_scene_mesh(const std::filesystem::path& path, std::vector<std::string>* warnings,
                             const LoadOptions& options) {
  RiggedAsset asset = load_asset(path, options);
  // Decoded textures are large: move them instead of letting the conversion copy them.
  std::vector<Texture> textures = std::move(asset.textures);
  asset.textures.clear();
  TriangleMesh mesh = scene_mesh_from_asset(asset);
  mesh.textures = std::move(textures);
  const std::size_t removed = clean_scene_mesh(mesh, path.string());
  if (warnings) {
    warnings->insert(warnings->end(), asset.warnings.begin(), asset.warnings.end());
    if (removed > 0)
      warnings->push_back(path.string() + ": skipped " + std::to_string(removed) +
                          " degenerate (zero-area) triangles");
  }
  return mesh;
}

}  // namespace a3syn
