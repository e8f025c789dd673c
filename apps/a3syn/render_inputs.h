#pragma once
// What `render` and `bench speed raster` load: a posed object placed in the world, a scene
// as one world-space triangle set, and the placement of a benchmark case (DESIGN.md 7).
#include <filesystem>
#include <optional>
#include <string>

#include "a3syn/asset/triangle_mesh.h"
#include "a3syn/pipeline/placement.h"
#include "a3syn/rig/pose.h"

namespace a3syn::cli {

//! Where and how an object stands: clip time (or the rest pose) and the placement
//! translation + R_y(yaw) * scale * (asset world-space vertices).
struct ObjectPlacement {
  std::string clip;  //!< empty = rest pose
  double time = 0;
  Similarity placement;
  //! RESULT.json (fit or pipeline): its bone rotations and similarity replace `placement`
  std::filesystem::path result;
  //! --size/--yaw/--at when given: they replace the similarity (bone rotations stay)
  std::optional<PlacementOptions> drop;
};

//! The asset's vertices at the placement, as a flat mesh with its materials and textures.
//! InvalidInput for an asset without triangles, an unknown clip, a clip with a result.
TriangleMesh posed_object_mesh(const std::filesystem::path& asset_path,
                               const ObjectPlacement& placement);

//! Every mesh of the scene file in world space, one triangle set (the scene module's loader:
//! degenerate triangles dropped, InvalidInput for an empty scene).
TriangleMesh load_scene(const std::filesystem::path& scene_path);

//! A case of an a3syn-cases/1 file: object and scene paths (relative to root) and the
//! initial (rest pose) or target (clip) placement. InvalidInput naming the file and field.
struct CaseInputs {
  std::filesystem::path object;
  std::filesystem::path scene;
  ObjectPlacement placement;
};
CaseInputs read_case(const std::filesystem::path& cases_file, const std::filesystem::path& root,
                     const std::string& id, bool target);

}  // namespace a3syn::cli
