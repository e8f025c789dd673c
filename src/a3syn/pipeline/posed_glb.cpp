#include "a3syn/pipeline/posed_glb.h"

#include <algorithm>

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

bool is_ancestor_or_self(const RiggedAsset& a, int ancestor, int node) {
  for (int v = node; v >= 0; v = a.nodes[v].parent)
    if (v == ancestor) return true;
  return false;
}

//! The lowest node above every joint of the skin that is not a joint itself (the armature
//! object, in Blender's terms), or `fallback`. Blender's importer (3.4, "guess original bind
//! pose", on by default) rebuilds a bone's bind pose from the inverse bind matrices only where
//! the bone's parent is a joint or the skin's skeleton; any other bone takes its node's TRS,
//! which here is the solved pose. ShibaInu's separate skeleton roots (Body and four IK
//! controllers under the non-joint AnimalArmature) then got their posed TRS as bind poses,
//! and vertices blended between them came out up to 0.23% of the diagonal off.
int armature_node(const RiggedAsset& a, const Skin& skin, int fallback) {
  if (skin.joints.empty()) return fallback;
  const auto is_joint = [&](int n) {
    return std::find(skin.joints.begin(), skin.joints.end(), n) != skin.joints.end();
  };
  for (int v = a.nodes[skin.joints.front()].parent; v >= 0; v = a.nodes[v].parent)
    if (!is_joint(v) && std::all_of(skin.joints.begin(), skin.joints.end(),
                                    [&](int j) { return is_ancestor_or_self(a, v, j); }))
      return v;
  return fallback;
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
  for (Skin& s : posed.skins) s.skeleton = armature_node(posed, s, armature);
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
