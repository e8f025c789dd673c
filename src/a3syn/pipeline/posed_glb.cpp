#include "a3syn/pipeline/posed_glb.h"

#include "a3syn/asset/asset_edit.h"
#include "a3syn/asset/gltf_writer.h"
#include "a3syn/rig/freeze_pose.h"

namespace a3syn {
namespace {

//! One STEP key at t = 0 per TRS path of every TRS node: the pose as an action.
Clip pose_action(const RiggedAsset& posed, const std::string& name) {
  Clip clip;
  clip.name = name;
  for (std::size_t i = 0; i < posed.nodes.size(); ++i) {
    const Node& n = posed.nodes[i];
    // Matrix nodes cannot be animated; a skinned mesh's own node does not move it (and the
    // validator warns about animating one).
    if (n.has_matrix || (n.mesh >= 0 && n.skin >= 0)) continue;
    const auto add = [&](ChannelPath path, std::vector<double> value) {
      AnimationSampler s;
      s.input = {0.0};
      s.components = static_cast<int>(value.size());
      s.output = std::move(value);
      s.interpolation = Interpolation::Step;
      clip.channels.push_back({static_cast<int>(i), path, static_cast<int>(clip.samplers.size())});
      clip.samplers.push_back(std::move(s));
    };
    const Quat q = n.rotation.normalized();
    add(ChannelPath::Translation, {n.translation.x(), n.translation.y(), n.translation.z()});
    add(ChannelPath::Rotation, {q.x(), q.y(), q.z(), q.w()});
    add(ChannelPath::Scale, {n.scale.x(), n.scale.y(), n.scale.z()});
  }
  return clip;
}

}  // namespace

RiggedAsset posed_asset_for_export(const RiggedAsset& asset, const RigState& state,
                                   const Pose& pose, const PosedGlbOptions& o) {
  RiggedAsset posed = freeze_pose(asset, state, pose);
  std::vector<Clip> clips{pose_action(posed, o.pose_name)};
  if (o.keep_clips) clips.insert(clips.end(), asset.clips.begin(), asset.clips.end());
  posed.clips = std::move(clips);
  add_root_transform(posed, pose.global.matrix(), o.armature_name);
  const int armature = posed.roots.front();
  for (Skin& s : posed.skins) s.skeleton = armature;
  if (o.scene && !o.scene->triangles.empty()) {
    // Scene first in the node list, rig after it: both stay roots of the default scene.
    RiggedAsset combined = asset_from_triangle_mesh(*o.scene, o.scene_name);
    merge_assets(combined, posed);
    return combined;
  }
  return posed;
}

void write_posed_glb(const RiggedAsset& asset, const RigState& state, const Pose& pose,
                     const std::filesystem::path& path, const PosedGlbOptions& options) {
  GltfWriteOptions w;
  w.write_animations = true;
  write_gltf(posed_asset_for_export(asset, state, pose, options), path, w);
}

}  // namespace a3syn
