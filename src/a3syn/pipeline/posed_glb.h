#pragma once
// The solved pose written back into the input asset (issue 11 item 1): the pose is the nodes'
// TRS (the rig stays editable), the global similarity sits on an armature root node above the
// rig, each skin's skeleton is the lowest non-joint node above its joints (so that Blender
// rebuilds the bind pose from the inverse bind matrices, not from the posed TRS), the first
// animation is a one-key action of the pose (Blender makes the first action active, so it must not
// be a clip that moves the rig elsewhere), and a scene can sit beside the rig in the same file
// without being parented to it.
#include <filesystem>
#include <string>

#include "a3syn/asset/triangle_mesh.h"
#include "a3syn/rig/pose.h"

namespace a3syn {

struct PosedGlbOptions {
  std::string pose_name = "a3syn_pose";  //!< name of the one-key action
  std::string armature_name = "Armature";
  bool keep_clips = false;              //!< the asset's own clips after the pose action
  const TriangleMesh* scene = nullptr;  //!< written as its own root node, or none
  std::string scene_name = "scene";
};

//! The asset in `state` with the articulation and placement of `pose`, as glTF/GLB by
//! extension, written atomically.
void write_posed_glb(const RiggedAsset& asset, const RigState& state, const Pose& pose,
                     const std::filesystem::path& path, const PosedGlbOptions& options = {});

//! The asset that write_posed_glb writes (for tests and other writers).
RiggedAsset posed_asset_for_export(const RiggedAsset& asset, const RigState& state,
                                   const Pose& pose, const PosedGlbOptions& options = {});

}  // namespace a3syn
