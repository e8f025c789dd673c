#include "a3syn/asset/gltf_writer.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>
#include <map>
#include <nlohmann/json.hpp>
#include <string>
#include <tuple>

#include "a3syn/asset/mesh_instances.h"
#include "a3syn/core/errors.h"
#include "a3syn/core/file_io.h"
#include "a3syn/core/png_codec.h"

namespace a3syn {

namespace {

using nlohmann::json;

constexpr int kFloat = 5126;
constexpr int kUnsignedShort = 5123;
constexpr int kUnsignedInt = 5125;
constexpr int kArrayBuffer = 34962;
constexpr int kElementArrayBuffer = 34963;

//! The binary buffer and the bufferViews/accessors that point into it: one accessor per
//! view, tightly packed, every view 4-byte aligned (so no byteStride is needed).
class BufferBuilder {
 public:
  int add_view(const void* data, std::size_t bytes, int target) {
    while (bin_.size() % 4) bin_.push_back(0);
    json view = {{"buffer", 0}, {"byteOffset", bin_.size()}, {"byteLength", bytes}};
    if (target) view["target"] = target;
    const auto* p = static_cast<const std::uint8_t*>(data);
    bin_.insert(bin_.end(), p, p + bytes);
    views_.push_back(std::move(view));
    return static_cast<int>(views_.size()) - 1;
  }

  //! Float accessor of count elements of `comps` components ("SCALAR", "VEC2", ...).
  int floats(const std::vector<float>& data, int comps, int target, bool min_max) {
    const std::size_t count = data.size() / comps;
    json acc = {{"bufferView", add_view(data.data(), data.size() * sizeof(float), target)},
                {"componentType", kFloat},
                {"count", count},
                {"type", type_name(comps)}};
    if (min_max) {
      std::vector<float> lo(comps, std::numeric_limits<float>::infinity());
      std::vector<float> hi(comps, -std::numeric_limits<float>::infinity());
      for (std::size_t i = 0; i < count; ++i)
        for (int c = 0; c < comps; ++c) {
          lo[c] = std::min(lo[c], data[i * comps + c]);
          hi[c] = std::max(hi[c], data[i * comps + c]);
        }
      // Written as the exact float values, so the validator's recomputed bounds match.
      acc["min"] = json::array();
      acc["max"] = json::array();
      for (int c = 0; c < comps; ++c) {
        acc["min"].push_back(static_cast<double>(lo[c]));
        acc["max"].push_back(static_cast<double>(hi[c]));
      }
    }
    return push(std::move(acc));
  }

  int ushorts(const std::vector<std::uint16_t>& data, int comps, int target) {
    return push({{"bufferView", add_view(data.data(), data.size() * 2, target)},
                 {"componentType", kUnsignedShort},
                 {"count", data.size() / comps},
                 {"type", type_name(comps)}});
  }

  int uints(const std::vector<std::uint32_t>& data, int target) {
    return push({{"bufferView", add_view(data.data(), data.size() * 4, target)},
                 {"componentType", kUnsignedInt},
                 {"count", data.size()},
                 {"type", "SCALAR"}});
  }

  int matrices(const std::vector<Mat4>& ms) {
    std::vector<float> data;
    data.reserve(ms.size() * 16);
    for (const Mat4& m : ms)
      for (int c = 0; c < 4; ++c)
        for (int r = 0; r < 4; ++r)
          data.push_back(r == 3 ? (c == 3 ? 1.0f : 0.0f) : static_cast<float>(m(r, c)));
    return push({{"bufferView", add_view(data.data(), data.size() * sizeof(float), 0)},
                 {"componentType", kFloat},
                 {"count", ms.size()},
                 {"type", "MAT4"}});
  }

  std::vector<std::uint8_t>& bin() { return bin_; }
  json& views() { return views_; }
  json& accessors() { return accessors_; }

 private:
  static const char* type_name(int comps) {
    switch (comps) {
      case 1:
        return "SCALAR";
      case 2:
        return "VEC2";
      case 3:
        return "VEC3";
      case 4:
        return "VEC4";
      case 16:
        return "MAT4";
      default:
        throw InvalidInput("glTF writer: no accessor type has " + std::to_string(comps) +
                           " components");
    }
  }
  int push(json acc) {
    accessors_.push_back(std::move(acc));
    return static_cast<int>(accessors_.size()) - 1;
  }

  std::vector<std::uint8_t> bin_;
  json views_ = json::array();
  json accessors_ = json::array();
};

std::vector<float> flat3(const std::vector<Vec3>& v) {
  std::vector<float> out;
  out.reserve(v.size() * 3);
  for (const Vec3& p : v)
    for (int c = 0; c < 3; ++c) out.push_back(static_cast<float>(p[c]));
  return out;
}

//! Unit normals (the validator requires them); a degenerate normal becomes +Z.
std::vector<float> unit_normals(const std::vector<Vec3>& v) {
  std::vector<float> out;
  out.reserve(v.size() * 3);
  for (const Vec3& n : v) {
    const double len = n.norm();
    const Vec3 u = len > 1e-12 && std::isfinite(len) ? Vec3(n / len) : Vec3::UnitZ();
    for (int c = 0; c < 3; ++c) out.push_back(static_cast<float>(u[c]));
  }
  return out;
}

json vec_json(const double* v, int n) {
  json a = json::array();
  for (int i = 0; i < n; ++i) a.push_back(v[i]);
  return a;
}

json matrix_json(const Mat4& m) {
  json a = json::array();
  for (int c = 0; c < 4; ++c)
    for (int r = 0; r < 4; ++r) a.push_back(m(r, c));
  return a;
}

//! TRS of a matrix without shear (polar decomposition); false when it has shear.
bool decompose_trs(const Mat4& m, Vec3& t, Quat& q, Vec3& s) {
  t = m.topRightCorner<3, 1>();
  q = Quat::Identity();
  Mat3 A = m.topLeftCorner<3, 3>();
  for (int c = 0; c < 3; ++c) s[c] = A.col(c).norm();
  if (s.minCoeff() <= 0.0) return false;
  if (A.determinant() < 0) s.x() = -s.x();
  const Mat3 R = A * s.cwiseInverse().asDiagonal();
  q = Quat(R).normalized();
  const Mat3 back = q.toRotationMatrix() * s.asDiagonal();
  return (back - A).norm() <= 1e-9 * std::max(1.0, A.norm()) &&
         m.row(3) == Eigen::RowVector4d(0, 0, 0, 1);
}

void set_trs(json& node, const Vec3& t, const Quat& q, const Vec3& s) {
  if (!t.isZero(0.0)) node["translation"] = vec_json(t.data(), 3);
  const Quat u = q.normalized();
  if (u.coeffs() != Quat::Identity().coeffs()) node["rotation"] = vec_json(u.coeffs().data(), 4);
  if (!s.isOnes(0.0)) node["scale"] = vec_json(s.data(), 3);
}

//! Influences of one vertex after merging repeated joints and dropping zero weights.
struct Influence {
  int joint;
  double weight;
};

std::vector<Influence> vertex_influences(const Primitive& p, std::size_t v) {
  std::vector<Influence> out;
  for (int k = 0; k < p.influences_per_vertex; ++k) {
    const double w = p.weights[v * p.influences_per_vertex + k];
    if (!(w > 0.0) || !std::isfinite(w)) continue;
    const int j = p.joints[v * p.influences_per_vertex + k];
    auto it =
        std::find_if(out.begin(), out.end(), [j](const Influence& i) { return i.joint == j; });
    if (it != out.end())
      it->weight += w;
    else
      out.push_back({j, w});
  }
  return out;
}

class Writer {
 public:
  Writer(const RiggedAsset& asset, const std::filesystem::path& path,
         const GltfWriteOptions& options)
      : asset_(asset), path_(path), options_(options) {}

  json build() {
    const std::size_t n = asset_.nodes.size();
    if (!options_.rotations.empty() && options_.rotations.size() != n)
      throw InvalidInput(path_.string() + ": pose has " +
                         std::to_string(options_.rotations.size()) +
                         " rotations but the asset has " + std::to_string(n) + " nodes");
    json doc;
    // The source's credit and provenance travel with it (KhronosFox's CC-BY lives here).
    doc["asset"] = {{"version", "2.0"},
                    {"generator", asset_.generator.empty()
                                      ? options_.generator
                                      : options_.generator + " (from " + asset_.generator + ")"}};
    if (!asset_.copyright.empty()) doc["asset"]["copyright"] = asset_.copyright;
    put_extras(doc["asset"], asset_.asset_extras);
    write_images();
    write_materials();
    write_meshes();
    write_nodes();
    write_skins();
    if (options_.write_animations) write_animations();
    write_baked();
    doc["scene"] = 0;
    json scene = {{"nodes", scene_nodes_}};
    if (!asset_.scene_name.empty()) scene["name"] = asset_.scene_name;
    put_extras(scene, asset_.scene_extras);
    doc["scenes"] = json::array({scene});
    doc["nodes"] = nodes_;
    put(doc, "meshes", meshes_);
    put(doc, "skins", skins_);
    put(doc, "materials", materials_);
    put(doc, "textures", textures_);
    put(doc, "images", images_);
    put(doc, "samplers", samplers_);
    put(doc, "animations", animations_);
    put(doc, "accessors", buf_.accessors());
    put(doc, "bufferViews", buf_.views());
    return doc;
  }

  BufferBuilder& buffer() { return buf_; }

 private:
  static void put(json& doc, const char* key, const json& arr) {
    if (!arr.empty()) doc[key] = arr;
  }

  //! The reader's `extras` text back as JSON (text that does not parse is dropped: it came
  //! from code, not from a file).
  static void put_extras(json& obj, const std::string& extras) {
    if (extras.empty()) return;
    json e = json::parse(extras, nullptr, false);
    if (!e.is_discarded()) obj["extras"] = std::move(e);
  }

  void write_images() {
    for (const Texture& t : asset_.textures) {
      std::vector<std::uint8_t> png;
      const std::vector<std::uint8_t>* bytes = t.encoded.get();
      std::string mime = t.mime_type;
      if (bytes->empty() || (mime != "image/png" && mime != "image/jpeg")) {
        png = encode_png_bytes(t.width, t.height, 4, t.rgba->data(), t.rgba->size());
        bytes = &png;
        mime = "image/png";
      }
      json image = {{"bufferView", buf_.add_view(bytes->data(), bytes->size(), 0)},
                    {"mimeType", mime}};
      if (!t.name.empty()) image["name"] = t.name;
      images_.push_back(std::move(image));
      textures_.push_back({{"source", images_.size() - 1}, {"sampler", 0}});
    }
    // The model keeps no sampler settings; trilinear with repeat is the glTF default look.
    if (!asset_.textures.empty()) samplers_.push_back({{"magFilter", 9729}, {"minFilter", 9987}});
  }

  void write_materials() {
    for (const Material& m : asset_.materials) {
      json pbr;
      Vec4 c = m.base_color_factor.cwiseMax(0.0).cwiseMin(1.0);
      if (!c.isOnes(0.0)) pbr["baseColorFactor"] = vec_json(c.data(), 4);
      if (m.base_color_texture >= 0) {
        if (m.base_color_texture >= static_cast<int>(asset_.textures.size()))
          throw InvalidInput(path_.string() + ": material " + m.name + " names texture " +
                             std::to_string(m.base_color_texture) + " that does not exist");
        pbr["baseColorTexture"] = {{"index", m.base_color_texture}};
        if (m.base_color_texcoord != 0) pbr["baseColorTexture"]["texCoord"] = m.base_color_texcoord;
      }
      // glTF allows 0..1 only (assimp reports FBX values outside it).
      pbr["metallicFactor"] = std::clamp(m.metallic_factor, 0.0, 1.0);
      pbr["roughnessFactor"] = std::clamp(m.roughness_factor, 0.0, 1.0);
      json mat = {{"pbrMetallicRoughness", pbr}};
      if (!m.name.empty()) mat["name"] = m.name;
      if (m.double_sided) mat["doubleSided"] = true;
      if (!m.emissive_factor.isZero(0.0))
        mat["emissiveFactor"] = vec_json(m.emissive_factor.data(), 3);
      if (m.alpha_mode != "OPAQUE") mat["alphaMode"] = m.alpha_mode;
      if (m.alpha_mode == "MASK" && m.alpha_cutoff != 0.5) mat["alphaCutoff"] = m.alpha_cutoff;
      put_extras(mat, m.extras);
      materials_.push_back(std::move(mat));
    }
  }

  //! One glTF primitive; positions overrides the vertex positions (baked meshes) and
  //! skinned = write JOINTS/WEIGHTS (with `joint_count` joints in the skin).
  json primitive_json(const Primitive& p, const std::vector<Vec3>& positions, bool skinned,
                      int joint_count, std::size_t targets, bool with_morphs,
                      const std::string& where) {
    const std::size_t nv = positions.size();
    json attrs;
    attrs["POSITION"] = buf_.floats(flat3(positions), 3, kArrayBuffer, true);
    if (with_morphs && p.normals.size() == nv && nv > 0)
      attrs["NORMAL"] = buf_.floats(unit_normals(p.normals), 3, kArrayBuffer, false);
    for (std::size_t s = 0; s < p.texcoords.size(); ++s) {
      if (p.texcoords[s].size() != nv)
        throw InvalidInput(path_.string() + ": " + where + " TEXCOORD_" + std::to_string(s) +
                           " has " + std::to_string(p.texcoords[s].size()) + " entries for " +
                           std::to_string(nv) + " vertices");
      std::vector<float> uv;
      uv.reserve(nv * 2);
      for (const Vec2& t : p.texcoords[s]) {
        uv.push_back(static_cast<float>(t.x()));
        uv.push_back(static_cast<float>(t.y()));
      }
      attrs["TEXCOORD_" + std::to_string(s)] = buf_.floats(uv, 2, kArrayBuffer, false);
    }
    if (p.colors.size() == nv && nv > 0) {
      std::vector<float> col;
      col.reserve(nv * 4);
      for (const Vec4& c : p.colors)
        for (int k = 0; k < 4; ++k) col.push_back(static_cast<float>(std::clamp(c[k], 0.0, 1.0)));
      attrs["COLOR_0"] = buf_.floats(col, 4, kArrayBuffer, false);
    }
    if (skinned) write_influences(p, nv, joint_count, attrs, where);
    json prim = {{"attributes", attrs}};
    if (!p.triangles.empty()) {
      for (const Vec3i& t : p.triangles)
        for (int k = 0; k < 3; ++k)
          if (t[k] < 0 || t[k] >= static_cast<int>(nv))
            throw InvalidInput(path_.string() + ": " + where + " has a triangle index " +
                               std::to_string(t[k]) + " outside its " + std::to_string(nv) +
                               " vertices");
      // 65535 is the primitive-restart value of unsigned short indices, so it stays below.
      if (nv <= 65535) {
        std::vector<std::uint16_t> idx;
        idx.reserve(p.triangles.size() * 3);
        for (const Vec3i& t : p.triangles)
          for (int k = 0; k < 3; ++k) idx.push_back(static_cast<std::uint16_t>(t[k]));
        prim["indices"] = buf_.ushorts(idx, 1, kElementArrayBuffer);
      } else {
        std::vector<std::uint32_t> idx;
        idx.reserve(p.triangles.size() * 3);
        for (const Vec3i& t : p.triangles)
          for (int k = 0; k < 3; ++k) idx.push_back(static_cast<std::uint32_t>(t[k]));
        prim["indices"] = buf_.uints(idx, kElementArrayBuffer);
      }
      prim["mode"] = 4;
    } else {
      prim["mode"] = 0;  // points: a primitive without triangles
    }
    if (p.material >= 0) {
      if (p.material >= static_cast<int>(asset_.materials.size()))
        throw InvalidInput(path_.string() + ": " + where + " names material " +
                           std::to_string(p.material) + " that does not exist");
      prim["material"] = p.material;
    }
    if (with_morphs && targets > 0) {
      // Every primitive of a mesh needs the same target count; missing ones are zero.
      bool normals = true;
      for (std::size_t t = 0; t < targets; ++t)
        normals = normals && t < p.targets.size() && p.targets[t].normals.size() == nv;
      json tj = json::array();
      for (std::size_t t = 0; t < targets; ++t) {
        json target;
        std::vector<Vec3> d(nv, Vec3::Zero());
        if (t < p.targets.size() && p.targets[t].positions.size() == nv) d = p.targets[t].positions;
        target["POSITION"] = buf_.floats(flat3(d), 3, kArrayBuffer, true);
        if (normals)
          target["NORMAL"] = buf_.floats(flat3(p.targets[t].normals), 3, kArrayBuffer, false);
        tj.push_back(std::move(target));
      }
      prim["targets"] = tj;
    }
    return prim;
  }

  //! JOINTS_n (unsigned short) and WEIGHTS_n (float) in sets of four; each row renormalised
  //! in double, then the last weight set so that the float row sums to one.
  void write_influences(const Primitive& p, std::size_t nv, int joint_count, json& attrs,
                        const std::string& where) {
    std::vector<std::vector<Influence>> rows(nv);
    std::size_t kmax = 1;
    if (p.influences_per_vertex > 0 && (p.joints.size() != nv * p.influences_per_vertex ||
                                        p.weights.size() != nv * p.influences_per_vertex))
      throw InvalidInput(path_.string() + ": " + where + " has skin tables of the wrong size");
    for (std::size_t v = 0; v < nv; ++v) {
      rows[v] = vertex_influences(p, v);
      for (const Influence& in : rows[v])
        if (in.joint < 0 || in.joint >= joint_count)
          throw InvalidInput(path_.string() + ": " + where + " vertex " + std::to_string(v) +
                             " names joint " + std::to_string(in.joint) + " but its skin has " +
                             std::to_string(joint_count) + " joints");
      // A row without influence cannot be written as weights summing to one; it follows
      // joint 0 (the same place in the rest pose when the bind pose is the rest pose).
      if (rows[v].empty()) rows[v].push_back({0, 1.0});
      kmax = std::max(kmax, rows[v].size());
    }
    const std::size_t sets = (kmax + 3) / 4;
    std::vector<std::vector<std::uint16_t>> joints(sets, std::vector<std::uint16_t>(nv * 4, 0));
    std::vector<std::vector<float>> weights(sets, std::vector<float>(nv * 4, 0.0f));
    for (std::size_t v = 0; v < nv; ++v) {
      auto& row = rows[v];
      double sum = 0.0;
      for (const Influence& in : row) sum += in.weight;
      double rest = 0.0;
      for (std::size_t k = 0; k < row.size(); ++k) {
        float w;
        if (k + 1 < row.size()) {
          w = static_cast<float>(row[k].weight / sum);
          rest += static_cast<double>(w);
        } else {
          w = static_cast<float>(std::max(0.0, 1.0 - rest));
        }
        joints[k / 4][v * 4 + k % 4] = static_cast<std::uint16_t>(row[k].joint);
        weights[k / 4][v * 4 + k % 4] = w;
      }
    }
    for (std::size_t s = 0; s < sets; ++s) {
      attrs["JOINTS_" + std::to_string(s)] = buf_.ushorts(joints[s], 4, kArrayBuffer);
      attrs["WEIGHTS_" + std::to_string(s)] = buf_.floats(weights[s], 4, kArrayBuffer, false);
    }
  }

  void write_meshes() {
    // glTF binds JOINTS/WEIGHTS to the mesh, the skin to the node: a mesh used by nodes with
    // and without a skin is written twice (skinned and plain).
    const std::size_t nm = asset_.meshes.size();
    std::vector<int> skin_joints(nm, -1);  // joint count of the skin a node uses it with
    std::vector<bool> plain_use(nm, false);
    for (std::size_t i = 0; i < asset_.nodes.size(); ++i) {
      const Node& node = asset_.nodes[i];
      if (node.mesh < 0) continue;
      if (node.mesh >= static_cast<int>(nm))
        throw InvalidInput(path_.string() + ": node " + std::to_string(i) + " names mesh " +
                           std::to_string(node.mesh) + " that does not exist");
      if (node.skin >= static_cast<int>(asset_.skins.size()))
        throw InvalidInput(path_.string() + ": node " + std::to_string(i) + " names skin " +
                           std::to_string(node.skin) + " that does not exist");
      if (node.skin >= 0) {
        const int jc = static_cast<int>(asset_.skins[node.skin].joints.size());
        skin_joints[node.mesh] =
            skin_joints[node.mesh] < 0 ? jc : std::min(skin_joints[node.mesh], jc);
      } else {
        plain_use[node.mesh] = true;
      }
    }
    mesh_index_.assign(nm, -1);
    plain_index_.assign(nm, -1);
    for (std::size_t m = 0; m < nm; ++m) {
      if (skin_joints[m] >= 0)
        mesh_index_[m] = add_mesh(asset_.meshes[m], static_cast<int>(m), true, skin_joints[m]);
      if (plain_use[m] || skin_joints[m] < 0)
        plain_index_[m] = add_mesh(asset_.meshes[m], static_cast<int>(m), false, 0);
    }
  }

  int add_mesh(const Mesh& mesh, int index, bool skinned, int joint_count) {
    const std::size_t targets = morph_target_count(mesh);
    json prims = json::array();
    for (std::size_t pi = 0; pi < mesh.primitives.size(); ++pi) {
      const Primitive& p = mesh.primitives[pi];
      if (p.positions.empty()) continue;
      const std::string where =
          "mesh " + std::to_string(index) + " primitive " + std::to_string(pi);
      prims.push_back(primitive_json(p, p.positions, skinned, joint_count, targets, true, where));
    }
    if (prims.empty())
      throw InvalidInput(path_.string() + ": mesh " + std::to_string(index) + " has no vertices");
    json m = {{"primitives", prims}};
    if (!mesh.name.empty()) m["name"] = mesh.name;
    put_extras(m, mesh.extras);
    if (targets > 0) {
      std::vector<double> w = mesh.default_weights;
      w.resize(targets, 0.0);
      m["weights"] = w;
    }
    meshes_.push_back(std::move(m));
    return static_cast<int>(meshes_.size()) - 1;
  }

  void write_nodes() {
    const int n = static_cast<int>(asset_.nodes.size());
    std::vector<std::vector<int>> children;
    std::vector<int> roots;
    node_hierarchy(children, roots);
    mark_animated();
    for (int i = 0; i < n; ++i) nodes_.push_back(node_json(i, children[i]));
    parent_.resize(n);
    for (int i = 0; i < n; ++i) parent_[i] = asset_.nodes[i].parent;
    scene_roots(roots);
  }

  //! Children and roots as the parent links say, in the asset's order where the asset's
  //! own lists agree with the links (each once).
  void node_hierarchy(std::vector<std::vector<int>>& children, std::vector<int>& roots) const {
    const int n = static_cast<int>(asset_.nodes.size());
    children.assign(n, {});
    for (int i = 0; i < n; ++i) {
      for (int c : asset_.nodes[i].children)
        if (c >= 0 && c < n && asset_.nodes[c].parent == i &&
            std::find(children[i].begin(), children[i].end(), c) == children[i].end())
          children[i].push_back(c);
    }
    for (int r : asset_.roots)
      if (r >= 0 && r < n && asset_.nodes[r].parent < 0 &&
          std::find(roots.begin(), roots.end(), r) == roots.end())
        roots.push_back(r);
    for (int i = 0; i < n; ++i) {
      const int p = asset_.nodes[i].parent;
      if (p >= n)
        throw InvalidInput(path_.string() + ": node " + std::to_string(i) +
                           " has parent out of range");
      if (p < 0) {
        if (std::find(roots.begin(), roots.end(), i) == roots.end()) roots.push_back(i);
      } else if (std::find(children[p].begin(), children[p].end(), i) == children[p].end()) {
        children[p].push_back(i);
      }
    }
  }

  //! Nodes a clip moves (weights aside): glTF wants them as TRS.
  void mark_animated() {
    const int n = static_cast<int>(asset_.nodes.size());
    animated_.assign(n, false);
    for (const Clip& clip : asset_.clips)
      for (const AnimationChannel& ch : clip.channels)
        if (ch.node >= 0 && ch.node < n && ch.path != ChannelPath::Weights)
          animated_[ch.node] = true;
  }

  json node_json(int i, const std::vector<int>& children) const {
    const Node& node = asset_.nodes[i];
    json j = json::object();
    if (!node.name.empty()) j["name"] = node.name;
    put_extras(j, node.extras);
    put_transform(j, i);
    if (!children.empty()) j["children"] = children;
    if (node.mesh >= 0) {
      j["mesh"] = node.skin >= 0 ? mesh_index_[node.mesh] : plain_index_[node.mesh];
      if (node.skin >= 0) j["skin"] = node.skin;
      const std::size_t targets = morph_target_count(asset_.meshes[node.mesh]);
      if (!node.weights.empty() && targets > 0) {
        std::vector<double> w = node.weights;
        w.resize(targets, 0.0);
        j["weights"] = w;
      }
    }
    return j;
  }

  //! Node i's rest transform, turned by options_.rotations[i] (axis-angle, local frame).
  void put_transform(json& j, int i) const {
    const Node& node = asset_.nodes[i];
    const Vec3 a = options_.rotations.empty() ? Vec3::Zero() : options_.rotations[i];
    if (!node.has_matrix) {
      Quat q = node.rotation.normalized();
      if (a.squaredNorm() > 0) q = q * Quat(Eigen::AngleAxisd(a.norm(), a.normalized()));
      set_trs(j, node.translation, q, node.scale);
      return;
    }
    Mat4 M = node.matrix;
    if (a.squaredNorm() > 0) {
      Mat4 E = Mat4::Identity();
      E.topLeftCorner<3, 3>() = rotation_from_axis_angle(a);
      M = M * E;
    }
    Vec3 t, s;
    Quat q;
    // Animated nodes must be TRS in glTF; a shear-free matrix is written as TRS too.
    const bool trs = decompose_trs(M, t, q, s);
    if (!trs && animated_[i])
      // A singular or sheared matrix has no TRS: writing one would be made up.
      throw InvalidInput(
          path_.string() + ": node " + std::to_string(i) +
          (node.name.empty() ? "" : " (" + node.name + ")") +
          " is animated but its matrix has no TRS decomposition (zero scale or shear)");
    if (trs)
      set_trs(j, t, q, s);
    else if (!M.isIdentity(0.0))
      j["matrix"] = matrix_json(M);
  }

  //! The scene's root nodes: the asset's roots, under one a3syn_global node when
  //! options_.global moves them.
  void scene_roots(const std::vector<int>& roots) {
    const int n = static_cast<int>(asset_.nodes.size());
    if (options_.global.isIdentity(0.0)) {
      for (int r : roots) scene_nodes_.push_back(r);
      return;
    }
    Vec3 t, s;
    Quat q;
    json root = {{"name", "a3syn_global"}, {"children", roots}};
    if (decompose_trs(options_.global, t, q, s))
      set_trs(root, t, q, s);
    else
      root["matrix"] = matrix_json(options_.global);
    nodes_.push_back(std::move(root));
    for (int r : roots) parent_[r] = n;
    parent_.push_back(-1);
    scene_nodes_.push_back(n);
  }

  bool is_ancestor_or_self(int a, int node) const {
    for (int v = node; v >= 0; v = parent_[v])
      if (v == a) return true;
    return false;
  }

  void write_skins() {
    for (std::size_t si = 0; si < asset_.skins.size(); ++si) {
      const Skin& skin = asset_.skins[si];
      json j;
      if (!skin.name.empty()) j["name"] = skin.name;
      put_extras(j, skin.extras);
      for (int jn : skin.joints)
        if (jn < 0 || jn >= static_cast<int>(asset_.nodes.size()))
          throw InvalidInput(path_.string() + ": skin " + std::to_string(si) +
                             " names joint node " + std::to_string(jn) + " that does not exist");
      if (skin.joints.empty())
        throw InvalidInput(path_.string() + ": skin " + std::to_string(si) + " has no joints");
      j["joints"] = skin.joints;
      std::vector<Mat4> ibm = skin.inverse_bind;
      ibm.resize(skin.joints.size(), Mat4::Identity());
      j["inverseBindMatrices"] = buf_.matrices(ibm);
      // The hint is kept only where it is valid (an ancestor of every joint).
      if (skin.skeleton >= 0 && skin.skeleton < static_cast<int>(asset_.nodes.size()) &&
          std::all_of(skin.joints.begin(), skin.joints.end(),
                      [&](int jn) { return is_ancestor_or_self(skin.skeleton, jn); }))
        j["skeleton"] = skin.skeleton;
      skins_.push_back(std::move(j));
    }
  }

  void write_animations() {
    const int n = static_cast<int>(asset_.nodes.size());
    for (const Clip& clip : asset_.clips) {
      json samplers = json::array();
      json channels = json::array();
      std::map<int, int> sampler_index;  // clip sampler -> written sampler
      std::map<std::pair<int, int>, bool> seen;
      for (const AnimationChannel& ch : clip.channels) {
        if (ch.node < 0 || ch.node >= n || ch.sampler < 0 ||
            ch.sampler >= static_cast<int>(clip.samplers.size()))
          throw InvalidInput(path_.string() + ": clip " + clip.name + " has a channel with node " +
                             std::to_string(ch.node) + " / sampler " + std::to_string(ch.sampler) +
                             " out of range");
        std::size_t targets = 0;
        if (ch.path == ChannelPath::Weights) {
          const Node& node = asset_.nodes[ch.node];
          if (node.mesh < 0) continue;  // glTF forbids weights channels on nodes without morphs
          targets = morph_target_count(asset_.meshes[node.mesh]);
          if (targets == 0) continue;
        }
        if (!seen.emplace(std::pair(ch.node, static_cast<int>(ch.path)), true).second) continue;
        const AnimationSampler& s = clip.samplers[ch.sampler];
        if (s.input.empty()) continue;
        // Weights samplers are keyed per (sampler, target count), the rest per sampler.
        const int key = ch.path == ChannelPath::Weights
                            ? -1 - ch.sampler * 1024 - static_cast<int>(targets)
                            : ch.sampler;
        auto it = sampler_index.find(key);
        if (it == sampler_index.end()) {
          samplers.push_back(sampler_json(clip, s, ch.path, targets));
          it = sampler_index.emplace(key, static_cast<int>(samplers.size()) - 1).first;
        }
        static const char* kPaths[] = {"translation", "rotation", "scale", "weights"};
        channels.push_back(
            {{"sampler", it->second},
             {"target", {{"node", ch.node}, {"path", kPaths[static_cast<int>(ch.path)]}}}});
      }
      if (channels.empty()) continue;  // glTF requires at least one channel
      json anim = {{"samplers", samplers}, {"channels", channels}};
      if (!clip.name.empty()) anim["name"] = clip.name;
      put_extras(anim, clip.extras);
      animations_.push_back(std::move(anim));
    }
  }

  json sampler_json(const Clip& clip, const AnimationSampler& s, ChannelPath path,
                    std::size_t targets) {
    const std::size_t keys = s.input.size();
    std::vector<float> input(keys);
    for (std::size_t k = 0; k < keys; ++k) {
      input[k] = static_cast<float>(s.input[k]);
      if (!(input[k] >= 0.0f) || (k > 0 && !(input[k] > input[k - 1])))
        throw InvalidInput(path_.string() + ": clip " + clip.name +
                           " has key times that are negative or not increasing");
    }
    const bool cubic = s.interpolation == Interpolation::CubicSpline;
    const std::size_t per_key = cubic ? 3 : 1;
    const int expected = path == ChannelPath::Rotation  ? 4
                         : path == ChannelPath::Weights ? static_cast<int>(targets)
                                                        : 3;
    const int comps = s.components;
    if (path != ChannelPath::Weights && comps != expected)
      throw InvalidInput(path_.string() + ": clip " + clip.name + " has a sampler of " +
                         std::to_string(comps) + " components for a channel that needs " +
                         std::to_string(expected));
    if (comps <= 0 || s.output.size() != keys * per_key * comps)
      throw InvalidInput(path_.string() + ": clip " + clip.name +
                         " has a sampler whose output size does not match its keys");
    std::vector<float> out;
    out.reserve(keys * per_key * expected);
    for (std::size_t e = 0; e < keys * per_key; ++e) {
      const double* v = s.output.data() + e * comps;
      if (path == ChannelPath::Rotation && (!cubic || e % 3 == 1)) {
        Eigen::Map<const Eigen::Vector4d> q(v);
        const double len = q.norm();
        for (int c = 0; c < 4; ++c)
          out.push_back(static_cast<float>(len > 0 ? q[c] / len : (c == 3 ? 1.0 : 0.0)));
      } else {
        for (int c = 0; c < expected; ++c)
          out.push_back(c < comps ? static_cast<float>(v[c]) : 0.0f);
      }
    }
    json j;
    // Samplers share their key times (and clips their constant channels): one accessor per
    // distinct content, as the file had it, or a Blender export grows by half.
    j["input"] = shared_floats(input, 1, true);
    j["output"] = shared_floats(out, path == ChannelPath::Weights ? 1 : expected, false);
    static const char* kInterp[] = {"LINEAR", "STEP", "CUBICSPLINE"};
    j["interpolation"] = kInterp[static_cast<int>(s.interpolation)];
    return j;
  }

  void write_baked() {
    if (options_.baked_vertices.empty()) return;
    const std::vector<MeshInstance> instances = mesh_instances(asset_);
    const std::size_t vertex_count =
        instances.empty() ? 0 : instances.back().first_vertex + instances.back().vertex_count;
    if (options_.baked_vertices.size() != vertex_count)
      throw InvalidInput(path_.string() + ": " + std::to_string(options_.baked_vertices.size()) +
                         " baked vertices for an asset with " + std::to_string(vertex_count));
    for (const MeshInstance& inst : instances) {
      const Mesh& mesh = asset_.meshes[inst.mesh];
      json prims = json::array();
      std::size_t offset = inst.first_vertex;
      for (std::size_t pi = 0; pi < mesh.primitives.size(); ++pi) {
        const Primitive& p = mesh.primitives[pi];
        const std::size_t nv = p.positions.size();
        if (nv == 0) continue;
        std::vector<Vec3> pos(options_.baked_vertices.begin() + offset,
                              options_.baked_vertices.begin() + offset + nv);
        offset += nv;
        const std::string where =
            "baked mesh " + std::to_string(inst.mesh) + " primitive " + std::to_string(pi);
        prims.push_back(primitive_json(p, pos, false, 0, 0, false, where));
      }
      json m = {{"name", (mesh.name.empty() ? std::string("mesh") : mesh.name) + "_baked"},
                {"primitives", prims}};
      meshes_.push_back(std::move(m));
      const std::string node_name = asset_.nodes[inst.node].name;
      nodes_.push_back({{"name", (node_name.empty() ? std::string("node") : node_name) + "_baked"},
                        {"mesh", meshes_.size() - 1}});
      // Baked vertices are world space with the global similarity applied: a scene root.
      scene_nodes_.push_back(nodes_.size() - 1);
    }
  }

  const RiggedAsset& asset_;
  const std::filesystem::path& path_;
  const GltfWriteOptions& options_;
  BufferBuilder buf_;
  json nodes_ = json::array(), meshes_ = json::array(), skins_ = json::array(),
       materials_ = json::array(), textures_ = json::array(), images_ = json::array(),
       samplers_ = json::array(), animations_ = json::array();
  json scene_nodes_ = json::array();
  std::vector<int> mesh_index_, plain_index_, parent_;
  std::vector<bool> animated_;
  //! Animation accessors by (components, min/max, content).
  std::map<std::tuple<int, bool, std::vector<float>>, int> animation_accessors_;

  int shared_floats(const std::vector<float>& data, int comps, bool min_max) {
    auto key = std::make_tuple(comps, min_max, data);
    auto it = animation_accessors_.find(key);
    if (it == animation_accessors_.end())
      it = animation_accessors_.emplace(std::move(key), buf_.floats(data, comps, 0, min_max)).first;
    return it->second;
  }
};

std::string base64(const std::vector<std::uint8_t>& data) {
  static const char* kChars = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  std::string out;
  out.reserve((data.size() + 2) / 3 * 4);
  for (std::size_t i = 0; i < data.size(); i += 3) {
    const std::uint32_t b0 = data[i];
    const std::uint32_t b1 = i + 1 < data.size() ? data[i + 1] : 0;
    const std::uint32_t b2 = i + 2 < data.size() ? data[i + 2] : 0;
    const std::uint32_t v = (b0 << 16) | (b1 << 8) | b2;
    out.push_back(kChars[(v >> 18) & 63]);
    out.push_back(kChars[(v >> 12) & 63]);
    out.push_back(i + 1 < data.size() ? kChars[(v >> 6) & 63] : '=');
    out.push_back(i + 2 < data.size() ? kChars[v & 63] : '=');
  }
  return out;
}

void put_u32(std::vector<std::uint8_t>& out, std::uint32_t v) {
  for (int i = 0; i < 4; ++i) out.push_back(static_cast<std::uint8_t>(v >> (8 * i)));
}

}  // namespace

void write_gltf(const RiggedAsset& asset, const std::filesystem::path& path,
                const GltfWriteOptions& options) {
  std::string ext = path.extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  if (ext != ".glb" && ext != ".gltf")
    throw InvalidInput(path.string() + ": the glTF writer writes .glb or .gltf, not '" + ext + "'");
  Writer writer(asset, path, options);
  json doc = writer.build();
  std::vector<std::uint8_t>& bin = writer.buffer().bin();
  while (bin.size() % 4) bin.push_back(0);
  if (!bin.empty()) {
    json buffer = {{"byteLength", bin.size()}};
    if (ext == ".gltf") buffer["uri"] = "data:application/octet-stream;base64," + base64(bin);
    doc["buffers"] = json::array({buffer});
  }
  if (ext == ".gltf") {
    write_file_atomic(path, doc.dump(1) + "\n");
    return;
  }
  std::string text = doc.dump();
  while (text.size() % 4) text.push_back(' ');
  std::vector<std::uint8_t> out;
  const std::size_t total = 12 + 8 + text.size() + (bin.empty() ? 0 : 8 + bin.size());
  if (total > std::numeric_limits<std::uint32_t>::max())
    throw InvalidInput(path.string() + ": asset too large for a GLB (" + std::to_string(total) +
                       " bytes)");
  out.reserve(total);
  put_u32(out, 0x46546C67u);  // "glTF"
  put_u32(out, 2);
  put_u32(out, static_cast<std::uint32_t>(total));
  put_u32(out, static_cast<std::uint32_t>(text.size()));
  put_u32(out, 0x4E4F534Au);  // "JSON"
  out.insert(out.end(), text.begin(), text.end());
  if (!bin.empty()) {
    put_u32(out, static_cast<std::uint32_t>(bin.size()));
    put_u32(out, 0x004E4942u);  // "BIN\0"
    out.insert(out.end(), bin.begin(), bin.end());
  }
  write_file_atomic(path, out.data(), out.size());
}

}  // namespace a3syn
