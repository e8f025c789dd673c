#include "a3syn/asset/fbx_units.h"

#include <assimp/commonMetaData.h>

#include <cmath>
#include <optional>
#include <string>
#include <utility>

#include "a3syn/asset/asset_edit.h"

namespace a3syn {
namespace {

//! A number of the scene's metadata (FBX GlobalSettings), or none.
std::optional<double> metadata_number(const aiScene& scene, const char* key) {
  if (!scene.mMetaData) return std::nullopt;
  int i = 0;
  float f = 0;
  double d = 0;
  if (scene.mMetaData->Get(key, i)) return i;
  if (scene.mMetaData->Get(key, f)) return f;
  if (scene.mMetaData->Get(key, d)) return d;
  return std::nullopt;
}

//! assimp 5.2's FBX exporter writes UnitScaleFactor 1 and OriginalUnitScaleFactor 1 whatever
//! the scene's units are, and the same axes as Blender's exporter: only its Creator (assimp's
//! SourceAsset_Generator) tells its files apart.
bool written_by_assimp(const aiScene& scene) {
  aiString generator;
  return scene.mMetaData && scene.mMetaData->Get(AI_METADATA_SOURCE_GENERATOR, generator) &&
         std::string(generator.C_Str()).starts_with("Open Asset Import Library");
}

//! The file's axes as a rotation into glTF's (+X right, +Y up, +Z front), or identity with a
//! warning when they are not a rotation.
Mat3 axes_to_gltf(const aiScene& scene, RiggedAsset& asset) {
  const auto axis = [&](const char* key, const char* sign_key, int dflt) {
    const int a = static_cast<int>(metadata_number(scene, key).value_or(dflt));
    const double sign = metadata_number(scene, sign_key).value_or(1.0) < 0 ? -1.0 : 1.0;
    return std::pair{a, sign};
  };
  const auto [right, right_sign] = axis("CoordAxis", "CoordAxisSign", 0);
  const auto [up, up_sign] = axis("UpAxis", "UpAxisSign", 1);
  const auto [front, front_sign] = axis("FrontAxis", "FrontAxisSign", 2);
  if (right >= 0 && right < 3 && up >= 0 && up < 3 && front >= 0 && front < 3) {
    Mat3 M = Mat3::Zero();
    M(0, right) = right_sign;
    M(1, up) = up_sign;
    M(2, front) = front_sign;
    if (std::abs(M.determinant() - 1.0) < 1e-9) return M;
  }
  asset.warnings.push_back(asset.source.string() + ": FBX axes (CoordAxis " +
                           std::to_string(right) + ", UpAxis " + std::to_string(up) +
                           ", FrontAxis " + std::to_string(front) +
                           ") are not a rotation of glTF's; kept as stored");
  return Mat3::Identity();
}

}  // namespace

void apply_fbx_units(const aiScene& scene, RiggedAsset& asset) {
  if (asset.roots.empty() || written_by_assimp(scene)) return;
  const std::optional<double> unit = metadata_number(scene, "UnitScaleFactor");
  const double s = unit && *unit > 0 && std::isfinite(*unit) ? *unit / 100.0 : 1.0;
  const Mat3 R = axes_to_gltf(scene, asset);
  if (s == 1.0 && R.isIdentity(0.0)) return;
  bool root_animated = false;
  for (const Clip& c : asset.clips)
    for (const AnimationChannel& ch : c.channels) root_animated |= ch.node == asset.roots.front();
  Node& root = asset.nodes[asset.roots.front()];
  if (asset.roots.size() == 1 && !root_animated && !root.has_matrix) {
    // Folded into assimp's root node ("RootNode"): (sR)(T Q S) = [sR t] (R Q) (s S).
    root.translation = s * (R * root.translation);
    root.rotation = (Quat(R) * root.rotation).normalized();
    root.scale *= s;
  } else {
    Mat4 T = Mat4::Identity();
    T.topLeftCorner<3, 3>() = s * R;
    add_root_transform(asset, T, "fbx_units");
  }
}

}  // namespace a3syn
