#include "a3syn/asset/assimp_reader.h"

#include <assimp/config.h>
#include <assimp/postprocess.h>
#include <assimp/scene.h>
#include <algorithm>
#include <assimp/Importer.hpp>
#include <cctype>
#include <cmath>
#include <map>
#include <string>
#include <unordered_map>
#include <utility>
#include <vector>

#include "a3syn/asset/assimp_child.h"
#include "a3syn/asset/assimp_textures.h"
#include "a3syn/asset/fbx_units.h"
#include "a3syn/asset/ply_header.h"
#include "a3syn/core/errors.h"
#include "a3syn/core/file_io.h"

namespace a3syn {

namespace {

Mat4 to_mat4(const aiMatrix4x4& m) {
  Mat4 out;
  out << m.a1, m.a2, m.a3, m.a4, m.b1, m.b2, m.b3, m.b4, m.c1, m.c2, m.c3, m.c4, m.d1, m.d2, m.d3,
      m.d4;
  return out;
}

//! TRS of a node matrix; keeps the raw matrix when TRS does not reproduce it (shear).
void set_local_transform(Node& node, const Mat4& m) {
  const Mat3 A = m.topLeftCorner<3, 3>();
  Vec3 s(A.col(0).norm(), A.col(1).norm(), A.col(2).norm());
  node.translation = m.topRightCorner<3, 1>();
  if (s.minCoeff() > 0.0) {
    if (A.determinant() < 0) s.x() = -s.x();
    node.rotation = Quat(Mat3(A * s.cwiseInverse().asDiagonal())).normalized();
    node.scale = s;
    const Mat4 back = compose_trs(node.translation, node.rotation, node.scale);
    if ((back - m).norm() <= 1e-6 * std::max(1.0, m.norm())) return;
  }
  node.rotation = Quat::Identity();
  node.scale = Vec3::Ones();
  node.translation = Vec3::Zero();
  node.has_matrix = true;
  node.matrix = m;
}

class Converter {
 public:
  Converter(const aiScene& scene, const std::filesystem::path& path, RiggedAsset& out)
      : scene_(scene), path_(path), out_(out) {}

  void run() {
    add_nodes(scene_.mRootNode);
    out_.roots = {0};
    materials();
    for (std::size_t i = 0; i < ai_nodes_.size(); ++i) meshes_of(static_cast<int>(i));
    animations();
  }

 private:
  //! The node tree in depth-first order (a node before its children, children in order), with
  //! a stack of its own: a file's nesting depth must not be the call stack's.
  void add_nodes(const aiNode* root) {
    std::vector<std::pair<const aiNode*, int>> todo{{root, -1}};  // node, parent index
    while (!todo.empty()) {
      const auto [an, parent] = todo.back();
      todo.pop_back();
      const int index = static_cast<int>(out_.nodes.size());
      out_.nodes.emplace_back();
      ai_nodes_.push_back(an);
      Node& node = out_.nodes.back();
      node.name = an->mName.C_Str();
      node.parent = parent;
      set_local_transform(node, to_mat4(an->mTransformation));
      // First node of a name wins: bones and channels name nodes, and assimp keeps names
      // unique for the nodes they can point at.
      by_name_.try_emplace(node.name, index);
      if (parent >= 0) out_.nodes[parent].children.push_back(index);
      for (unsigned c = an->mNumChildren; c-- > 0;) todo.emplace_back(an->mChildren[c], index);
    }
  }

  void materials() {
    for (unsigned i = 0; i < scene_.mNumMaterials; ++i) {
      const aiMaterial* am = scene_.mMaterials[i];
      Material m;
      aiString name;
      if (am->Get(AI_MATKEY_NAME, name) == AI_SUCCESS) m.name = name.C_Str();
      aiColor4D c(1, 1, 1, 1);
      if (am->Get(AI_MATKEY_BASE_COLOR, c) == AI_SUCCESS ||
          am->Get(AI_MATKEY_COLOR_DIFFUSE, c) == AI_SUCCESS)
        m.base_color_factor = Vec4(c.r, c.g, c.b, c.a);
      float opacity = 1.0f;
      if (am->Get(AI_MATKEY_OPACITY, opacity) == AI_SUCCESS && opacity < 1.0f)
        m.base_color_factor[3] = opacity;
      int two_sided = 0;
      if (am->Get(AI_MATKEY_TWOSIDED, two_sided) == AI_SUCCESS) m.double_sided = two_sided != 0;
      // PBR factors where the format has them (glTF via assimp, FBX's PBR extensions).
      float f = 0.0f;
      // Only values glTF can hold: assimp's FBX reader reports e.g. roughness -0.58.
      if (am->Get(AI_MATKEY_METALLIC_FACTOR, f) == AI_SUCCESS && f >= 0 && f <= 1)
        m.metallic_factor = f;
      if (am->Get(AI_MATKEY_ROUGHNESS_FACTOR, f) == AI_SUCCESS && f >= 0 && f <= 1)
        m.roughness_factor = f;
      aiColor3D e(0, 0, 0);
      if (am->Get(AI_MATKEY_COLOR_EMISSIVE, e) == AI_SUCCESS)
        m.emissive_factor = Vec3(e.r, e.g, e.b);
      for (aiTextureType type : {aiTextureType_BASE_COLOR, aiTextureType_DIFFUSE}) {
        if (am->GetTextureCount(type) == 0) continue;
        aiString tex_path;
        unsigned uv_index = 0;
        if (am->GetTexture(type, 0, &tex_path, nullptr, &uv_index) != AI_SUCCESS) continue;
        std::string warning;
        const int t = texture_index(tex_path.C_Str(), warning);
        if (t >= 0) {
          m.base_color_texture = t;
          m.base_color_texcoord = static_cast<int>(uv_index);
        } else if (!warning.empty()) {
          out_.warnings.push_back(warning);
        }
        break;
      }
      out_.materials.push_back(std::move(m));
    }
  }

  int texture_index(const std::string& ref, std::string& warning) {
    auto it = texture_by_ref_.find(ref);
    if (it != texture_by_ref_.end()) return it->second;
    Texture tex;
    const aiTexture* embedded = scene_.GetEmbeddedTexture(ref.c_str());
    const bool ok = embedded ? decode_embedded_texture(*embedded, ref, tex, warning)
                             : load_texture_file(path_.parent_path(), ref, tex, warning);
    int index = -1;
    if (ok) {
      index = static_cast<int>(out_.textures.size());
      out_.textures.push_back(std::move(tex));
    }
    texture_by_ref_[ref] = index;
    return index;
  }

  //! A node's aiMeshes become one Mesh (one primitive each) on that node; with bones they share
  //! one Skin. Meshes without bones on a node that also has boned ones go to a child node.
  void meshes_of(int ni) {
    const aiNode* an = ai_nodes_[ni];
    std::vector<const aiMesh*> boned, rigid;
    for (unsigned k = 0; k < an->mNumMeshes; ++k) {
      const aiMesh* m = scene_.mMeshes[an->mMeshes[k]];
      if (!(m->mPrimitiveTypes & aiPrimitiveType_TRIANGLE) || m->mNumVertices == 0) continue;
      (m->mNumBones > 0 ? boned : rigid).push_back(m);
    }
    if (!boned.empty()) {
      out_.nodes[ni].mesh = make_mesh(boned, out_.nodes[ni].name, true);
      out_.nodes[ni].skin = static_cast<int>(out_.skins.size()) - 1;
    }
    if (!rigid.empty()) {
      int target = ni;
      if (!boned.empty()) {
        target = static_cast<int>(out_.nodes.size());
        Node child;
        child.name = out_.nodes[ni].name + "_rigid";
        child.parent = ni;
        out_.nodes.push_back(child);
        out_.nodes[ni].children.push_back(target);
      }
      out_.nodes[target].mesh = make_mesh(rigid, out_.nodes[ni].name, false);
    }
  }

  int make_mesh(const std::vector<const aiMesh*>& parts, const std::string& node_name,
                bool skinned) {
    Mesh mesh;
    mesh.name =
        parts.size() == 1 && parts[0]->mName.length > 0 ? parts[0]->mName.C_Str() : node_name;
    Skin skin;
    skin.name = node_name;
    std::map<int, int> joint_of_node;  // node -> joint index in skin
    std::size_t targets = 0;
    for (const aiMesh* m : parts) targets = std::max<std::size_t>(targets, m->mNumAnimMeshes);
    for (const aiMesh* m : parts) {
      Primitive p = primitive_geometry(m);
      morph_targets(m, targets, p, mesh);
      if (skinned) skin_weights(m, skin, joint_of_node, p);
      mesh.primitives.push_back(std::move(p));
    }
    if (mesh.default_weights.size() < targets) mesh.default_weights.resize(targets, 0.0);
    if (skinned) out_.skins.push_back(std::move(skin));
    out_.meshes.push_back(std::move(mesh));
    return static_cast<int>(out_.meshes.size()) - 1;
  }

  //! Vertices, normals, UV sets, colours, triangles and material of one assimp mesh.
  Primitive primitive_geometry(const aiMesh* m) const {
    Primitive p;
    const unsigned nv = m->mNumVertices;
    p.positions.reserve(nv);
    for (unsigned v = 0; v < nv; ++v)
      p.positions.emplace_back(m->mVertices[v].x, m->mVertices[v].y, m->mVertices[v].z);
    if (m->mNormals)
      for (unsigned v = 0; v < nv; ++v)
        p.normals.emplace_back(m->mNormals[v].x, m->mNormals[v].y, m->mNormals[v].z);
    for (unsigned s = 0; s < AI_MAX_NUMBER_OF_TEXTURECOORDS && m->mTextureCoords[s]; ++s) {
      p.texcoords.emplace_back();
      // aiProcess_FlipUVs already put (0,0) at the image's top-left, as glTF has it.
      for (unsigned v = 0; v < nv; ++v)
        p.texcoords.back().emplace_back(m->mTextureCoords[s][v].x, m->mTextureCoords[s][v].y);
    }
    if (m->mColors[0])
      for (unsigned v = 0; v < nv; ++v)
        p.colors.emplace_back(m->mColors[0][v].r, m->mColors[0][v].g, m->mColors[0][v].b,
                              m->mColors[0][v].a);
    for (unsigned f = 0; f < m->mNumFaces; ++f) {
      const aiFace& face = m->mFaces[f];
      if (face.mNumIndices != 3) continue;  // points and lines of a mixed mesh
      p.triangles.emplace_back(face.mIndices[0], face.mIndices[1], face.mIndices[2]);
    }
    p.material = static_cast<int>(m->mMaterialIndex) < static_cast<int>(out_.materials.size())
                     ? static_cast<int>(m->mMaterialIndex)
                     : -1;
    return p;
  }

  //! `targets` morph targets on p (the mesh's largest count: a part with fewer gets empty
  //! ones) and their default weights on mesh.
  static void morph_targets(const aiMesh* m, std::size_t targets, Primitive& p, Mesh& mesh) {
    const unsigned nv = m->mNumVertices;
    for (unsigned t = 0; t < targets; ++t) {
      MorphTarget target;
      if (t < m->mNumAnimMeshes) {
        const aiAnimMesh* am = m->mAnimMeshes[t];
        // assimp stores morphed positions (base + delta); the model keeps deltas.
        if (am->mVertices && am->mNumVertices == nv)
          for (unsigned v = 0; v < nv; ++v)
            target.positions.push_back(
                Vec3(am->mVertices[v].x, am->mVertices[v].y, am->mVertices[v].z) - p.positions[v]);
        if (am->mNormals && am->mNumVertices == nv && m->mNormals)
          for (unsigned v = 0; v < nv; ++v)
            target.normals.push_back(Vec3(am->mNormals[v].x, am->mNormals[v].y, am->mNormals[v].z) -
                                     p.normals[v]);
        if (mesh.default_weights.size() <= t) mesh.default_weights.resize(t + 1, 0.0);
        mesh.default_weights[t] = am->mWeight;
      }
      p.targets.push_back(std::move(target));
    }
  }

  //! The mesh's bone weights as joints of `skin` (joints shared by the node's meshes, in
  //! first-seen order), padded to whole JOINTS/WEIGHTS sets of four.
  void skin_weights(const aiMesh* m, Skin& skin, std::map<int, int>& joint_of_node, Primitive& p) {
    const unsigned nv = m->mNumVertices;
    std::vector<std::vector<std::pair<int, float>>> rows(nv);
    for (unsigned b = 0; b < m->mNumBones; ++b) {
      const aiBone* bone = m->mBones[b];
      auto it = by_name_.find(bone->mName.C_Str());
      if (it == by_name_.end())
        throw InvalidInput(path_.string() + ": bone '" + std::string(bone->mName.C_Str()) +
                           "' of mesh '" + m->mName.C_Str() + "' names no node");
      auto [jt, fresh] =
          joint_of_node.try_emplace(it->second, static_cast<int>(skin.joints.size()));
      if (fresh) {
        skin.joints.push_back(it->second);
        skin.inverse_bind.push_back(to_mat4(bone->mOffsetMatrix));
      } else if (!skin.inverse_bind[jt->second].isApprox(to_mat4(bone->mOffsetMatrix), 1e-6)) {
        out_.warnings.push_back(path_.string() + ": bone '" + bone->mName.C_Str() +
                                "' has different offset matrices in the meshes of node '" +
                                skin.name + "'; the first is used");
      }
      for (unsigned w = 0; w < bone->mNumWeights; ++w) {
        const aiVertexWeight& vw = bone->mWeights[w];
        if (vw.mVertexId >= nv)
          throw InvalidInput(path_.string() + ": bone '" + std::string(bone->mName.C_Str()) +
                             "' weights vertex " + std::to_string(vw.mVertexId) +
                             " of a mesh with " + std::to_string(nv));
        rows[vw.mVertexId].emplace_back(jt->second, vw.mWeight);
      }
    }
    std::size_t k = 0;
    for (const auto& r : rows) k = std::max(k, r.size());
    k = std::max<std::size_t>(4, (k + 3) / 4 * 4);  // whole JOINTS/WEIGHTS sets of four
    p.influences_per_vertex = static_cast<int>(k);
    p.joints.assign(nv * k, 0);
    p.weights.assign(nv * k, 0.0f);
    for (unsigned v = 0; v < nv; ++v)
      for (std::size_t i = 0; i < rows[v].size(); ++i) {
        p.joints[v * k + i] = rows[v][i].first;
        p.weights[v * k + i] = rows[v][i].second;
      }
  }

  //! Key times in seconds, strictly increasing: a repeated time keeps its last value.
  template <typename Key, typename Emit>
  void keys_to_sampler(const Key* keys, unsigned count, double tps, int components, Emit emit,
                       AnimationSampler& s) {
    s.components = components;
    for (unsigned k = 0; k < count; ++k) {
      const double t = keys[k].mTime / tps;
      if (!s.input.empty() && !(t > s.input.back())) {
        if (t < s.input.back()) continue;  // out of order: dropped
        s.input.pop_back();
        s.output.resize(s.output.size() - components);
      }
      s.input.push_back(t);
      emit(keys[k], s.output);
    }
  }

  void animations() {
    for (unsigned a = 0; a < scene_.mNumAnimations; ++a) {
      const aiAnimation* an = scene_.mAnimations[a];
      double tps = an->mTicksPerSecond;
      if (!(tps > 0)) {
        tps = 25.0;  // assimp's convention when the file does not say
        out_.warnings.push_back(path_.string() + ": animation '" + an->mName.C_Str() +
                                "' has no ticks per second; 25 assumed");
      }
      Clip clip;
      clip.name = an->mName.length ? an->mName.C_Str() : "animation_" + std::to_string(a);
      const double t0 = first_key_tick(an);
      node_channels(an, tps, t0, clip);
      morph_channels(an, tps, t0, clip);
      if (!clip.channels.empty()) out_.clips.push_back(std::move(clip));
    }
  }

  //! The tick the clip starts from: times are shifted so the clip starts at 0 (glTF forbids
  //! negative key times), and a clip with keys only after 0 keeps its lead-in.
  static double first_key_tick(const aiAnimation* an) {
    double t0 = std::numeric_limits<double>::infinity();
    for (unsigned c = 0; c < an->mNumChannels; ++c) {
      const aiNodeAnim* ch = an->mChannels[c];
      if (ch->mNumPositionKeys) t0 = std::min(t0, ch->mPositionKeys[0].mTime);
      if (ch->mNumRotationKeys) t0 = std::min(t0, ch->mRotationKeys[0].mTime);
      if (ch->mNumScalingKeys) t0 = std::min(t0, ch->mScalingKeys[0].mTime);
    }
    return std::isfinite(t0) ? std::min(t0, 0.0) : 0.0;
  }

  //! A sampler with keys (shifted by t0 ticks) and its channel on `node`; empty ones are
  //! dropped.
  static void add_channel(Clip& clip, double t0, double tps, int node, ChannelPath path,
                          AnimationSampler&& s) {
    if (s.input.empty()) return;
    for (double& t : s.input) t -= t0 / tps;
    clip.samplers.push_back(std::move(s));
    clip.channels.push_back({node, path, static_cast<int>(clip.samplers.size()) - 1});
    clip.duration = std::max(clip.duration, clip.samplers.back().input.back());
  }

  //! Translation, rotation and scale keys of every node channel.
  void node_channels(const aiAnimation* an, double tps, double t0, Clip& clip) {
    for (unsigned c = 0; c < an->mNumChannels; ++c) {
      const aiNodeAnim* ch = an->mChannels[c];
      auto it = by_name_.find(ch->mNodeName.C_Str());
      if (it == by_name_.end()) {
        out_.warnings.push_back(path_.string() + ": animation '" + clip.name + "' drives node '" +
                                ch->mNodeName.C_Str() + "' that does not exist; channel dropped");
        continue;
      }
      const int node = it->second;
      AnimationSampler tr, rot, sc;
      keys_to_sampler(
          ch->mPositionKeys, ch->mNumPositionKeys, tps, 3,
          [](const aiVectorKey& k, std::vector<double>& o) {
            o.insert(o.end(), {k.mValue.x, k.mValue.y, k.mValue.z});
          },
          tr);
      keys_to_sampler(
          ch->mRotationKeys, ch->mNumRotationKeys, tps, 4,
          [](const aiQuatKey& k, std::vector<double>& o) {
            o.insert(o.end(), {k.mValue.x, k.mValue.y, k.mValue.z, k.mValue.w});
          },
          rot);
      keys_to_sampler(
          ch->mScalingKeys, ch->mNumScalingKeys, tps, 3,
          [](const aiVectorKey& k, std::vector<double>& o) {
            o.insert(o.end(), {k.mValue.x, k.mValue.y, k.mValue.z});
          },
          sc);
      add_channel(clip, t0, tps, node, ChannelPath::Translation, std::move(tr));
      add_channel(clip, t0, tps, node, ChannelPath::Rotation, std::move(rot));
      add_channel(clip, t0, tps, node, ChannelPath::Scale, std::move(sc));
    }
  }

  //! Morph weight keys, one weight per target of the node's mesh.
  void morph_channels(const aiAnimation* an, double tps, double t0, Clip& clip) {
    for (unsigned c = 0; c < an->mNumMorphMeshChannels; ++c) {
      const aiMeshMorphAnim* ch = an->mMorphMeshChannels[c];
      // The channel names the node carrying the mesh (assimp may append "*<index>").
      std::string name = ch->mName.C_Str();
      if (auto star = name.rfind('*'); star != std::string::npos) name = name.substr(0, star);
      auto it = by_name_.find(name);
      if (it == by_name_.end() || out_.nodes[it->second].mesh < 0) {
        out_.warnings.push_back(path_.string() + ": morph animation of '" + name +
                                "' names no mesh node; dropped");
        continue;
      }
      const int node = it->second;
      const std::size_t targets = morph_target_count(out_.meshes[out_.nodes[node].mesh]);
      if (targets == 0) continue;
      AnimationSampler s;
      const int comps = static_cast<int>(targets);
      keys_to_sampler(
          ch->mKeys, ch->mNumKeys, tps, comps,
          [comps](const aiMeshMorphKey& k, std::vector<double>& o) {
            const std::size_t at = o.size();
            o.resize(at + comps, 0.0);
            for (unsigned i = 0; i < k.mNumValuesAndWeights; ++i)
              if (k.mValues[i] < static_cast<unsigned>(comps)) o[at + k.mValues[i]] = k.mWeights[i];
          },
          s);
      add_channel(clip, t0, tps, node, ChannelPath::Weights, std::move(s));
    }
  }

  const aiScene& scene_;
  const std::filesystem::path& path_;
  RiggedAsset& out_;
  std::vector<const aiNode*> ai_nodes_;
  std::unordered_map<std::string, int> by_name_;
  std::map<std::string, int> texture_by_ref_;
};

}  // namespace

namespace {

// Pivot helper nodes ("$AssimpFbx$") would add joints the file does not have.
void configure(Assimp::Importer& importer) {
  importer.SetPropertyBool(AI_CONFIG_IMPORT_FBX_PRESERVE_PIVOTS, false);
}

// Vertex order stays the file's (no JoinIdenticalVertices); UVs flipped to glTF's top-left.
constexpr unsigned kFlags =
    aiProcess_Triangulate | aiProcess_FlipUVs | aiProcess_ValidateDataStructure;

RiggedAsset convert(const Assimp::Importer& importer, const aiScene* scene,
                    const std::filesystem::path& path) {
  if (!scene || !scene->mRootNode)
    throw InvalidInput(path.string() + ": assimp cannot import it: " + importer.GetErrorString());
  if (scene->mFlags & AI_SCENE_FLAGS_INCOMPLETE)
    throw InvalidInput(path.string() + ": assimp imported an incomplete scene (" +
                       importer.GetErrorString() + ")");
  RiggedAsset asset;
  asset.source = path;
  Converter(*scene, path, asset).run();
  std::string ext = path.extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  if (ext == ".fbx") apply_fbx_units(*scene, asset);
  if (asset.meshes.empty())
    throw InvalidInput(path.string() + ": not a model (assimp found no triangle meshes)");
  return asset;
}

}  // namespace

RiggedAsset read_with_assimp_in_process(const std::filesystem::path& path) {
  std::error_code ec;
  if (!std::filesystem::exists(path, ec)) throw IoError(path.string() + ": file not found");
  std::string ext = path.extension().string();
  for (char& c : ext) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  if (ext == ".ply") {
    const std::vector<std::uint8_t> bytes = read_file_bytes(path);
    check_ply_header(bytes.data(), bytes.size(), path.string());
  }
  Assimp::Importer importer;
  configure(importer);
  return convert(importer, importer.ReadFile(path.string(), kFlags), path);
}

RiggedAsset read_with_assimp(const std::filesystem::path& path, const ImportLimits& limits) {
  return import_in_child([&] { return read_with_assimp_in_process(path); }, path.string(), limits);
}

RiggedAsset read_with_assimp_bytes(const std::vector<std::uint8_t>& bytes,
                                   const std::string& extension, const std::string& name,
                                   const ImportLimits& limits) {
  if (bytes.empty()) throw InvalidInput(name + ": empty file");
  // Ours, so in this process (and under the fuzzer's coverage).
  if (extension == "ply") check_ply_header(bytes.data(), bytes.size(), name);
  return import_in_child(
      [&] {
        Assimp::Importer importer;
        configure(importer);
        return convert(
            importer,
            importer.ReadFileFromMemory(bytes.data(), bytes.size(), kFlags, extension.c_str()),
            name);
      },
      name, limits);
}

}  // namespace a3syn
