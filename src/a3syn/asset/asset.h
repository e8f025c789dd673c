#pragma once
// RiggedAsset: a rigged object as a glTF file means it, independent of the file format.
// Readers (glTF, assimp) fill it; the writer, rig checks and the rig module read it.
#include <cstdint>
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "a3syn/core/math.h"

namespace a3syn {

//! Immutable bytes shared by every copy, never null. An asset's textures travel into every
//! posed mesh (the clip source poses hundreds of candidates); copies share the pixels.
using SharedBytes = std::shared_ptr<const std::vector<std::uint8_t>>;
inline SharedBytes share_bytes(std::vector<std::uint8_t> bytes) {
  return std::make_shared<const std::vector<std::uint8_t>>(std::move(bytes));
}

//! Decoded image, always 8-bit RGBA, rows top to bottom as stored in the file
//! (glTF UV (0,0) is the top-left corner of the image).
struct Texture {
  std::string name;
  int width = 0;
  int height = 0;
  SharedBytes rgba = share_bytes({});     //!< width * height * 4
  std::string mime_type;                  //!< "image/png" or "image/jpeg" of the source
  SharedBytes encoded = share_bytes({});  //!< original bytes when known (the writer reuses them)
};

struct Material {
  std::string name;
  Vec4 base_color_factor = Vec4::Ones();  //!< linear RGBA
  int base_color_texture = -1;            //!< index into RiggedAsset::textures
  int base_color_texcoord = 0;            //!< which TEXCOORD_n set
  bool double_sided = false;
  //! A matte dielectric (how a3syn renders) for materials built in code; the readers set
  //! the file's values (glTF's own defaults when a file says nothing: 1 and 1).
  double metallic_factor = 0.0;
  double roughness_factor = 1.0;
  Vec3 emissive_factor = Vec3::Zero();
  std::string alpha_mode = "OPAQUE";  //!< OPAQUE, MASK or BLEND
  double alpha_cutoff = 0.5;
  std::string extras;  //!< the file's `extras` as JSON text (empty = none), kept for writing
};

//! Per-vertex displacements of one morph target (POSITION only; normals are optional).
struct MorphTarget {
  std::vector<Vec3> positions;  //!< #V, empty when the target has no POSITION
  std::vector<Vec3> normals;    //!< #V or empty
};

struct Primitive {
  std::vector<Vec3> positions;               //!< #V bind-pose positions (mesh space)
  std::vector<Vec3> normals;                 //!< #V or empty
  std::vector<std::vector<Vec2>> texcoords;  //!< TEXCOORD_n sets, each #V
  std::vector<Vec4> colors;                  //!< COLOR_0 as linear RGBA, #V or empty
  std::vector<Vec3i> triangles;              //!< #F, indices into positions
  //! Skin influences, all JOINTS_n/WEIGHTS_n sets concatenated: #V by influences_per_vertex,
  //! row-major. Joint indices point into the skin's joint list. Weights are as stored in the
  //! file (integers already mapped to [0,1]) and NOT renormalised here: the rig module
  //! normalises, and rig checks report how far rows drift from one.
  int influences_per_vertex = 0;
  std::vector<int> joints;
  std::vector<float> weights;
  std::vector<MorphTarget> targets;
  int material = -1;
};

struct Mesh {
  std::string name;
  std::vector<Primitive> primitives;
  std::vector<double> default_weights;  //!< morph weights, one per target (may be empty)
  std::string extras;                   //!< JSON text or empty
};

//! Morph targets of a mesh: the largest count of its primitives (one weight each).
std::size_t morph_target_count(const Mesh& mesh);

struct Node {
  std::string name;
  int parent = -1;
  std::vector<int> children;
  //! Rest local transform as TRS (a node given by `matrix` is decomposed at load; if the
  //! matrix has shear, has_matrix stays true and matrix is used as the local transform).
  Vec3 translation = Vec3::Zero();
  Quat rotation = Quat::Identity();
  Vec3 scale = Vec3::Ones();
  bool has_matrix = false;
  Mat4 matrix = Mat4::Identity();
  int mesh = -1;
  int skin = -1;
  std::vector<double> weights;  //!< node-level morph weights override (may be empty)
  std::string extras;           //!< JSON text or empty

  Mat4 local_matrix() const {
    return has_matrix ? matrix : compose_trs(translation, rotation, scale);
  }
};

struct Skin {
  std::string name;
  std::vector<int> joints;         //!< node indices
  std::vector<Mat4> inverse_bind;  //!< one per joint (identity when the file has none)
  int skeleton = -1;               //!< hint only
  std::string extras;              //!< JSON text or empty
};

enum class Interpolation { Linear, Step, CubicSpline };
enum class ChannelPath { Translation, Rotation, Scale, Weights };

struct AnimationSampler {
  std::vector<double> input;   //!< key times, seconds, increasing
  std::vector<double> output;  //!< flat; components values per key (x3 for CUBICSPLINE:
                               //!< in-tangent, value, out-tangent); quaternions are x,y,z,w
  int components = 0;          //!< 3, 4, or the morph target count for weights
  Interpolation interpolation = Interpolation::Linear;
};

struct AnimationChannel {
  int node = -1;
  ChannelPath path = ChannelPath::Translation;
  int sampler = -1;
};

struct Clip {
  std::string name;
  std::vector<AnimationSampler> samplers;
  std::vector<AnimationChannel> channels;
  double duration = 0.0;  //!< last key time over all samplers
  std::string extras;     //!< JSON text or empty
};

struct RiggedAsset {
  std::filesystem::path source;  //!< file it came from (empty for assets built in code)
  std::vector<Node> nodes;
  std::vector<int> roots;  //!< root nodes of the default scene, in file order
  std::vector<Mesh> meshes;
  std::vector<Skin> skins;
  std::vector<Material> materials;
  std::vector<Texture> textures;
  std::vector<Clip> clips;
  std::vector<std::string> warnings;  //!< loader findings that did not stop the load
  //! What a writer must carry over (the file's credit and provenance): asset.copyright,
  //! asset.generator, the default scene's name, `extras` of the asset and the scene (JSON).
  std::string copyright;
  std::string generator;
  std::string scene_name;
  std::string asset_extras;
  std::string scene_extras;

  //! Index of the clip with this name, or -1.
  int find_clip(const std::string& name) const;
};

}  // namespace a3syn
