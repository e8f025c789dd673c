#include "a3syn/asset/gltf_reader.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstring>
#include <limits>
#include <map>
#include <optional>
#include <set>

#include "a3syn/asset/gltf_accessor.h"
#include "a3syn/asset/gltf_json.h"
#include "a3syn/asset/image_decode.h"
#include "a3syn/asset/node_order.h"
#include "a3syn/core/base64.h"
#include "a3syn/core/errors.h"
#include "a3syn/core/file_io.h"
#include "a3syn/core/format.h"

namespace a3syn {

namespace {

using gltf::AccessorReader;
using gltf::AccessorValues;
using gltf::Context;
using gltf::json;

constexpr std::uint32_t kGlbMagic = 0x46546C67;  // "glTF"
constexpr std::uint32_t kChunkJson = 0x4E4F534A;
constexpr std::uint32_t kChunkBin = 0x004E4942;

std::uint32_t le32(const std::uint8_t* p) {
  return static_cast<std::uint32_t>(p[0]) | static_cast<std::uint32_t>(p[1]) << 8 |
         static_cast<std::uint32_t>(p[2]) << 16 | static_cast<std::uint32_t>(p[3]) << 24;
}

// Extensions whose absence of support changes nothing a3syn reads: quantised attributes are
// decoded by the generic accessor path; unlit and emissive strength only affect shading.
const std::set<std::string>& supported_extensions() {
  static const std::set<std::string> s = {"KHR_mesh_quantization", "KHR_materials_unlit",
                                          "KHR_materials_emissive_strength"};
  return s;
}

struct Container {
  json doc;
  bool glb = false;
  bool has_bin = false;
  std::vector<std::uint8_t> bin;
};

// Real rigs and scenes have thousands of nodes at most; every later pass (hierarchy checks,
// skins, forward kinematics) is linear, but a file must not make them run for minutes.
constexpr std::size_t kMaxNodes = 200000;

// Counts the elements of the top-level "nodes" array and stops at the first past the limit;
// everything else is read and dropped. (nlohmann's parser callback would do it in the DOM
// parse itself, but it is quadratic in an array's length: 50,000 nodes took 1.3 s.)
class NodeCounter : public nlohmann::json_sax<json> {
 public:
  bool over() const { return count_ > kMaxNodes; }
  bool null() override { return true; }
  bool boolean(bool) override { return true; }
  bool number_integer(number_integer_t) override { return true; }
  bool number_unsigned(number_unsigned_t) override { return true; }
  bool number_float(number_float_t, const string_t&) override { return true; }
  bool string(string_t&) override { return true; }
  bool binary(binary_t&) override { return true; }
  bool start_object(std::size_t) override { return open(); }
  bool end_object() override { return close(); }
  bool start_array(std::size_t) override { return open(); }
  bool end_array() override { return close(); }
  bool key(string_t& k) override {
    if (depth_ == 1) in_nodes_ = k == "nodes";
    return true;
  }
  // A parse error is left to the DOM parse, whose message says where.
  bool parse_error(std::size_t, const std::string&, const nlohmann::detail::exception&) override {
    return false;
  }

 private:
  bool open() {
    if (in_nodes_ && depth_ == 2) ++count_;
    ++depth_;
    return !over();
  }
  bool close() {
    --depth_;
    return true;
  }
  int depth_ = 0;
  bool in_nodes_ = false;
  std::size_t count_ = 0;
};

json parse_json(const Context& ctx, const char* begin, const char* end, bool in_glb) {
  // A UTF-8 byte order mark is not JSON but some writers put one in front.
  if (end - begin >= 3 && std::memcmp(begin, "\xEF\xBB\xBF", 3) == 0) begin += 3;
  // A text that could hold more nodes than the limit (each at least "{}," ) is counted first,
  // so a file of a million nodes stops at the limit instead of being built whole (a 24 MB chain
  // took 0.9 s of CPU and 300 MB before read_nodes saw its size). Rigs' JSON is smaller.
  if (static_cast<std::size_t>(end - begin) > 3 * kMaxNodes) {
    NodeCounter counter;
    json::sax_parse(begin, end, &counter);
    if (counter.over())
      ctx.fail("the file has more nodes than the limit of " + std::to_string(kMaxNodes));
  }
  try {
    return json::parse(begin, end);
  } catch (const json::exception& e) {
    // Parse errors and numbers beyond double range (out_of_range 406); nlohmann's message
    // already says where ("at line 3, column 7").
    std::string what = e.what();
    if (const auto p = what.find("] "); p != std::string::npos) what = what.substr(p + 2);
    ctx.fail(std::string(in_glb ? "GLB JSON chunk is not valid JSON: " : "invalid JSON: ") + what);
  }
}

Container parse_container(const Context& ctx, const std::vector<std::uint8_t>& bytes) {
  Container c;
  if (bytes.size() >= 4 && le32(bytes.data()) == kGlbMagic) {
    c.glb = true;
    if (bytes.size() < 12)
      ctx.fail("truncated GLB: " + std::to_string(bytes.size()) + " bytes, the header alone is 12");
    const std::uint32_t version = le32(bytes.data() + 4);
    if (version != 2)
      ctx.fail("GLB version " + std::to_string(version) + " is not supported (only glTF 2.0)");
    const std::uint64_t length = le32(bytes.data() + 8);
    if (length > bytes.size())
      ctx.fail("truncated GLB: header says " + std::to_string(length) + " bytes, the file has " +
               std::to_string(bytes.size()));
    if (length < bytes.size())
      ctx.warn("GLB: " + std::to_string(bytes.size() - length) +
               " bytes after the length the header gives are ignored");
    std::size_t pos = 12;
    bool have_json = false;
    int chunk = 0;
    while (pos < length) {
      if (length - pos < 8)
        ctx.fail("truncated GLB: chunk " + std::to_string(chunk) + " header at byte " +
                 std::to_string(pos) + " needs 8 bytes, " + std::to_string(length - pos) + " left");
      const std::uint64_t clen = le32(bytes.data() + pos);
      const std::uint32_t ctype = le32(bytes.data() + pos + 4);
      const std::size_t start = pos + 8;
      if (clen > length - start)
        ctx.fail("truncated GLB: chunk " + std::to_string(chunk) + " says " + std::to_string(clen) +
                 " bytes, only " + std::to_string(length - start) + " remain");
      if (chunk == 0 && ctype != kChunkJson) ctx.fail("GLB: the first chunk is not JSON");
      if (ctype == kChunkJson && chunk == 0) {
        c.doc = parse_json(ctx, reinterpret_cast<const char*>(bytes.data() + start),
                           reinterpret_cast<const char*>(bytes.data() + start + clen), true);
        have_json = true;
      } else if (ctype == kChunkBin && !c.has_bin && chunk == 1) {
        c.bin.assign(bytes.begin() + static_cast<std::ptrdiff_t>(start),
                     bytes.begin() + static_cast<std::ptrdiff_t>(start + clen));
        c.has_bin = true;
      } else {
        ctx.warn("GLB: chunk " + std::to_string(chunk) + " of unknown type or position ignored");
      }
      if (clen % 4 != 0)
        ctx.warn("GLB: chunk " + std::to_string(chunk) + " length is not a multiple of 4");
      pos = start + clen;
      ++chunk;
    }
    if (!have_json) ctx.fail("truncated GLB: no JSON chunk");
    return c;
  }
  // Not GLB: glTF JSON, or not a model at all.
  std::size_t first = 0;
  if (bytes.size() >= 3 && std::memcmp(bytes.data(), "\xEF\xBB\xBF", 3) == 0) first = 3;
  while (first < bytes.size() && std::isspace(bytes[first])) ++first;
  if (first == bytes.size() || bytes[first] != '{')
    ctx.fail(
        "not a model (neither a GLB nor glTF JSON: " +
        std::string(bytes.empty() ? "the file is empty" : "it does not start with 'glTF' or '{'") +
        ")");
  c.doc = parse_json(ctx, reinterpret_cast<const char*>(bytes.data()),
                     reinterpret_cast<const char*>(bytes.data() + bytes.size()), false);
  return c;
}

std::string percent_decode(const std::string& s) {
  std::string out;
  out.reserve(s.size());
  for (std::size_t i = 0; i < s.size(); ++i) {
    if (s[i] == '%' && i + 2 < s.size() && std::isxdigit(static_cast<unsigned char>(s[i + 1])) &&
        std::isxdigit(static_cast<unsigned char>(s[i + 2]))) {
      out.push_back(static_cast<char>(std::stoi(s.substr(i + 1, 2), nullptr, 16)));
      i += 2;
    } else {
      out.push_back(s[i]);
    }
  }
  return out;
}

// Bytes of a URI: a data URI (base64) or a file relative to base_dir. mime gets the data
// URI's media type when there is one.
std::vector<std::uint8_t> load_uri(const Context& ctx, const std::filesystem::path& base_dir,
                                   const std::string& uri, const std::string& where,
                                   std::string* mime) {
  if (uri.rfind("data:", 0) == 0) {
    const std::size_t comma = uri.find(',');
    if (comma == std::string::npos) ctx.fail(where + ": data URI without ','");
    const std::string header = uri.substr(5, comma - 5);
    if (mime) *mime = header.substr(0, header.find(';'));
    const std::string_view payload(uri.data() + comma + 1, uri.size() - comma - 1);
    std::vector<std::uint8_t> out;
    if (header.size() >= 7 && header.compare(header.size() - 7, 7, ";base64") == 0) {
      if (!decode_base64(payload, out)) ctx.fail(where + ": data URI is not valid base64");
    } else {
      const std::string text = percent_decode(std::string(payload));
      out.assign(text.begin(), text.end());
    }
    return out;
  }
  std::string rel = uri;
  if (rel.rfind("file://", 0) == 0) rel = rel.substr(7);
  const auto scheme = rel.find("://");
  if (scheme != std::string::npos && scheme < rel.find('/'))
    ctx.fail(where + ": URI '" + uri +
             "' is not a local file (only relative paths and data URIs are read)");
  const std::filesystem::path p = base_dir / std::filesystem::path(percent_decode(rel));
  try {
    return read_file_bytes(p);
  } catch (const IoError& e) {
    throw IoError(ctx.file + ": " + where + ": " + e.what());
  }
}

std::vector<std::vector<std::uint8_t>> load_buffers(const Context& ctx, const json& doc,
                                                    Container& c,
                                                    const std::filesystem::path& base_dir) {
  const json& buffers = gltf::array_member(ctx, doc, "buffers", "document");
  std::vector<std::vector<std::uint8_t>> out(buffers.size());
  for (std::size_t i = 0; i < buffers.size(); ++i) {
    const json& b = buffers[i];
    const std::string where = "buffer " + std::to_string(i);
    const std::int64_t len = gltf::int_member(ctx, b, "byteLength", -1, where);
    if (len < 0) ctx.fail(where + ": byteLength is missing or negative");
    const json* uri = gltf::find(b, "uri");
    if (!uri) {
      if (!(c.glb && i == 0 && c.has_bin))
        ctx.fail(where + " has no uri and the file has no GLB BIN chunk for it");
      out[i] = std::move(c.bin);
      if (out[i].size() < static_cast<std::size_t>(len))
        ctx.fail("truncated GLB: BIN chunk has " + std::to_string(out[i].size()) +
                 " bytes, buffer 0 byteLength is " + std::to_string(len));
    } else {
      if (!uri->is_string()) ctx.fail(where + ".uri is not a string");
      out[i] = load_uri(ctx, base_dir, uri->get<std::string>(), where, nullptr);
      if (out[i].size() < static_cast<std::size_t>(len))
        ctx.fail(where + " ('" +
                 (uri->get<std::string>().rfind("data:", 0) == 0 ? std::string("data URI")
                                                                 : uri->get<std::string>()) +
                 "') has " + std::to_string(out[i].size()) + " bytes but byteLength says " +
                 std::to_string(len));
    }
    // Accessors are checked against the declared length, not against padding beyond it.
    out[i].resize(static_cast<std::size_t>(len));
  }
  return out;
}

// Node matrix into TRS when it is one (no shear, affine), else false.
bool decompose_trs(const Mat4& M, Vec3& t, Quat& r, Vec3& s) {
  if ((M.row(3) - Eigen::RowVector4d(0, 0, 0, 1)).cwiseAbs().maxCoeff() > 1e-9) return false;
  const Mat3 A = M.topLeftCorner<3, 3>();
  Vec3 len(A.col(0).norm(), A.col(1).norm(), A.col(2).norm());
  if (!(len.minCoeff() > 1e-12 * std::max(1.0, len.maxCoeff()))) return false;
  if (A.determinant() < 0) len.x() = -len.x();  // a mirror is a negative scale
  const Mat3 R = A * len.cwiseInverse().asDiagonal();
  if ((R.transpose() * R - Mat3::Identity()).cwiseAbs().maxCoeff() > 1e-6) return false;
  t = M.topRightCorner<3, 1>();
  r = Quat(R).normalized();
  s = len;
  return true;
}

//! An object's `extras` as compact JSON text (empty when absent), for the writer to carry.
std::string extras_text(const json& obj) {
  const json* e = gltf::find(obj, "extras");
  return e ? e->dump() : std::string();
}

void read_nodes(const Context& ctx, const json& doc, RiggedAsset& asset) {
  const json& nodes = gltf::array_member(ctx, doc, "nodes", "document");
  const std::size_t meshes = gltf::array_member(ctx, doc, "meshes", "document").size();
  const std::size_t skins = gltf::array_member(ctx, doc, "skins", "document").size();
  if (nodes.size() > kMaxNodes)  // parse_json stops sooner; this holds for any document
    ctx.fail("the file has " + std::to_string(nodes.size()) + " nodes, more than the limit of " +
             std::to_string(kMaxNodes));
  asset.nodes.resize(nodes.size());
  for (std::size_t i = 0; i < nodes.size(); ++i) {
    const json& n = nodes[i];
    const std::string where = "node " + std::to_string(i);
    Node& node = asset.nodes[i];
    node.name = gltf::string_member(ctx, n, "name", "", where);
    node.extras = extras_text(n);
    node.mesh = gltf::index_member(ctx, n, "mesh", meshes, "meshes", where);
    node.skin = gltf::index_member(ctx, n, "skin", skins, "skins", where);
    if (node.skin >= 0 && node.mesh < 0) ctx.warn(where + " has a skin but no mesh");
    for (const json& w : gltf::array_member(ctx, n, "weights", where)) {
      if (!w.is_number()) ctx.fail(where + ".weights has a non-number");
      node.weights.push_back(w.get<double>());
    }
    const std::vector<double> m = gltf::number_array(ctx, n, "matrix", 16, where);
    if (!m.empty()) {
      if (gltf::find(n, "translation") || gltf::find(n, "rotation") || gltf::find(n, "scale"))
        ctx.warn(where + " has both matrix and TRS; the matrix is used");
      node.matrix = Eigen::Map<const Mat4>(m.data());  // column-major, as glTF stores it
      if (!decompose_trs(node.matrix, node.translation, node.rotation, node.scale)) {
        node.has_matrix = true;
        node.translation = node.matrix.topRightCorner<3, 1>();
      }
      continue;
    }
    const std::vector<double> t = gltf::number_array(ctx, n, "translation", 3, where);
    const std::vector<double> r = gltf::number_array(ctx, n, "rotation", 4, where);
    const std::vector<double> s = gltf::number_array(ctx, n, "scale", 3, where);
    if (!t.empty()) node.translation = Vec3(t[0], t[1], t[2]);
    if (!r.empty()) {
      node.rotation = Quat(r[3], r[0], r[1], r[2]);
      const double norm = node.rotation.norm();
      if (!(norm > 0)) ctx.fail(where + ".rotation is a zero quaternion");
      if (std::abs(norm - 1.0) > 1e-3)
        ctx.warn(where + ".rotation is not unit length (" + std::to_string(norm) + "); normalised");
      node.rotation.normalize();
    }
    if (!s.empty()) node.scale = Vec3(s[0], s[1], s[2]);
  }
  for (std::size_t i = 0; i < nodes.size(); ++i) {
    const std::string where = "node " + std::to_string(i);
    for (const json& cj : gltf::array_member(ctx, nodes[i], "children", where)) {
      if (!cj.is_number_integer()) ctx.fail(where + ".children has a non-integer");
      const std::int64_t c = cj.get<std::int64_t>();
      if (c < 0 || static_cast<std::size_t>(c) >= nodes.size())
        ctx.fail(where + " has child " + std::to_string(c) + " but the file has " +
                 std::to_string(nodes.size()) + " nodes");
      Node& child = asset.nodes[c];
      if (child.parent >= 0)
        ctx.fail("node " + std::to_string(c) + " is a child of both node " +
                 std::to_string(child.parent) + " and node " + std::to_string(i));
      if (static_cast<std::size_t>(c) == i) ctx.fail(where + " is its own child");
      child.parent = static_cast<int>(i);
      asset.nodes[i].children.push_back(static_cast<int>(c));
    }
  }
  try {
    (void)topological_order(asset);
  } catch (const InvalidInput& e) {
    ctx.fail(e.what());
  }
}

void triangles_from_indices(const Context& ctx, const std::vector<std::uint32_t>& idx, int mode,
                            const std::string& where, std::vector<Vec3i>& out) {
  auto tri = [&](std::uint32_t a, std::uint32_t b, std::uint32_t c, bool drop_degenerate) {
    if (drop_degenerate && (a == b || b == c || a == c)) return;
    out.emplace_back(static_cast<int>(a), static_cast<int>(b), static_cast<int>(c));
  };
  const std::size_t n = idx.size();
  if (mode == 4) {
    if (n % 3 != 0)
      ctx.warn(where + ": " + std::to_string(n % 3) +
               " indices after the last full triangle ignored");
    out.reserve(n / 3);
    for (std::size_t i = 0; i + 2 < n; i += 3) tri(idx[i], idx[i + 1], idx[i + 2], false);
  } else if (mode == 5) {
    // glTF 2.0 section 3.7.2.1: odd triangles swap their last two vertices to keep winding.
    for (std::size_t i = 0; i + 2 < n; ++i) {
      if (i % 2 == 0)
        tri(idx[i], idx[i + 1], idx[i + 2], true);
      else
        tri(idx[i], idx[i + 2], idx[i + 1], true);
    }
  } else if (mode == 6) {
    for (std::size_t i = 0; i + 2 < n; ++i) tri(idx[i + 1], idx[i + 2], idx[0], true);
  }
}

std::vector<Vec3> to_vec3(const AccessorValues& a) {
  std::vector<Vec3> out(a.count);
  for (std::size_t i = 0; i < a.count; ++i)
    out[i] = Vec3(a.values[3 * i], a.values[3 * i + 1], a.values[3 * i + 2]);
  return out;
}

class GltfBuilder {
 public:
  GltfBuilder(const Context& ctx, const json& doc, AccessorReader& reader, RiggedAsset& asset,
              const std::filesystem::path& base_dir,
              const std::vector<std::vector<std::uint8_t>>& buffers, const GltfReadOptions& options)
      : ctx_(ctx),
        doc_(doc),
        reader_(reader),
        asset_(asset),
        base_dir_(base_dir),
        buffers_(buffers),
        options_(options) {}

  void meshes();
  void skins();
  void check_skinned_joints();
  void materials_and_textures();
  void read_textures();
  void read_materials();
  void animations();
  void scene();

 private:
  std::shared_ptr<const AccessorValues> attribute(const json& attrs, const std::string& key,
                                                  const std::string& where, int width,
                                                  std::size_t count, bool normalized = false);
  Primitive primitive(const json& p, const std::string& where);
  void vertex_attributes(const json& attrs, const std::string& where, Primitive& prim);
  void skin_influences(const json& attrs, const std::string& where, Primitive& prim);
  void morph_targets(const json& p, const std::string& where, Primitive& prim);
  void triangles(const json& p, const std::string& where, Primitive& prim);
  bool image_bytes(int image, std::vector<std::uint8_t>& bytes, std::string& mime);
  std::optional<AnimationChannel> channel(const json& c, const std::string& cwhere,
                                          std::size_t samplers, int& comp);
  int morph_weight_count(int node, const std::string& cwhere);
  AnimationSampler sampler(const json& js, const std::string& swhere, int components);

  const Context& ctx_;
  const json& doc_;
  AccessorReader& reader_;
  RiggedAsset& asset_;
  std::filesystem::path base_dir_;
  const std::vector<std::vector<std::uint8_t>>& buffers_;
  const GltfReadOptions& options_;
};

std::shared_ptr<const AccessorValues> GltfBuilder::attribute(const json& attrs,
                                                             const std::string& key,
                                                             const std::string& where, int width,
                                                             std::size_t count, bool normalized) {
  const int a = gltf::index_member(ctx_, attrs, key.c_str(), reader_.accessor_count(), "accessors",
                                   where + " attributes");
  if (a < 0) return nullptr;
  auto v = reader_.read(a, key + " of " + where, normalized);
  if (width > 0 && v->width != width)
    ctx_.fail("accessor " + std::to_string(a) + " (" + key + " of " + where + ") has " +
              std::to_string(v->width) + " components, " + key + " needs " + std::to_string(width));
  if (count != static_cast<std::size_t>(-1) && v->count != count)
    ctx_.fail("accessor " + std::to_string(a) + " (" + key + " of " + where + ") has " +
              std::to_string(v->count) + " elements but POSITION has " + std::to_string(count));
  return v;
}

Primitive GltfBuilder::primitive(const json& p, const std::string& where) {
  Primitive prim;
  const json* attrs_p = gltf::find(p, "attributes");
  if (!attrs_p || !attrs_p->is_object()) ctx_.fail(where + " has no attributes object");
  const json& attrs = *attrs_p;
  prim.material = gltf::index_member(ctx_, p, "material",
                                     gltf::array_member(ctx_, doc_, "materials", "document").size(),
                                     "materials", where);
  const auto pos = attribute(attrs, "POSITION", where, 3, static_cast<std::size_t>(-1));
  if (!pos) {
    ctx_.warn(where + " has no POSITION; it contributes no vertices");
    return prim;
  }
  prim.positions = to_vec3(*pos);  // the count every other attribute must have
  vertex_attributes(attrs, where, prim);
  skin_influences(attrs, where, prim);
  morph_targets(p, where, prim);
  triangles(p, where, prim);
  return prim;
}

// NORMAL, TEXCOORD_n and COLOR_0, each with POSITION's count.
void GltfBuilder::vertex_attributes(const json& attrs, const std::string& where, Primitive& prim) {
  const std::size_t nv = prim.positions.size();
  if (auto n = attribute(attrs, "NORMAL", where, 3, nv)) prim.normals = to_vec3(*n);
  for (int set = 0;; ++set) {
    auto uv = attribute(attrs, "TEXCOORD_" + std::to_string(set), where, 2, nv);
    if (!uv) break;
    std::vector<Vec2> t(nv);
    for (std::size_t i = 0; i < nv; ++i) t[i] = Vec2(uv->values[2 * i], uv->values[2 * i + 1]);
    prim.texcoords.push_back(std::move(t));
  }
  if (auto c = attribute(attrs, "COLOR_0", where, 0, nv)) {
    if (c->width != 3 && c->width != 4) ctx_.fail(where + ": COLOR_0 must be VEC3 or VEC4");
    prim.colors.resize(nv);
    for (std::size_t i = 0; i < nv; ++i) {
      const double* v = c->values.data() + i * c->width;
      prim.colors[i] = Vec4(v[0], v[1], v[2], c->width == 4 ? v[3] : 1.0);
    }
  }
}

void GltfBuilder::skin_influences(const json& attrs, const std::string& where, Primitive& prim) {
  const std::size_t nv = prim.positions.size();
  // JOINTS_n / WEIGHTS_n sets, concatenated four influences at a time.
  std::vector<std::shared_ptr<const AccessorValues>> jsets, wsets;
  for (int set = 0;; ++set) {
    const std::string jk = "JOINTS_" + std::to_string(set), wk = "WEIGHTS_" + std::to_string(set);
    const bool hj = gltf::find(attrs, jk.c_str()) != nullptr,
               hw = gltf::find(attrs, wk.c_str()) != nullptr;
    if (!hj && !hw) break;
    if (hj != hw) {
      ctx_.warn(where + " has " + (hj ? jk : wk) + " without " + (hj ? wk : jk) +
                "; that set is ignored");
      break;
    }
    auto j = attribute(attrs, jk, where, 4, nv);
    if (j->component_type == 5126 || j->normalized)
      ctx_.fail(format("%s: %s must be unsigned integers (componentType %d)", where.c_str(),
                       jk.c_str(), j->component_type));
    const int wi =
        gltf::index_member(ctx_, attrs, wk.c_str(), reader_.accessor_count(), "accessors", where);
    const json& wacc = (*gltf::find(doc_, "accessors"))[static_cast<std::size_t>(wi)];
    const bool w_int = gltf::int_member(ctx_, wacc, "componentType", 5126, wk) != 5126;
    if (w_int && !gltf::bool_member(ctx_, wacc, "normalized", false, wk))
      ctx_.warn(format("%s: %s is integer without normalized: true; read as normalised",
                       where.c_str(), wk.c_str()));
    auto w = attribute(attrs, wk, where, 4, nv, w_int);
    jsets.push_back(std::move(j));
    wsets.push_back(std::move(w));
  }
  if (!jsets.empty()) {
    const int sets = static_cast<int>(jsets.size());
    prim.influences_per_vertex = 4 * sets;
    prim.joints.resize(nv * prim.influences_per_vertex);
    prim.weights.resize(nv * prim.influences_per_vertex);
    for (std::size_t v = 0; v < nv; ++v)
      for (int s = 0; s < sets; ++s)
        for (int k = 0; k < 4; ++k) {
          const double jv = jsets[s]->values[4 * v + k];
          if (!(jv >= 0 && jv <= static_cast<double>(std::numeric_limits<int>::max())))
            ctx_.fail(where + " vertex " + std::to_string(v) + ": joint index " +
                      std::to_string(jv) + " is out of range");
          prim.joints[v * prim.influences_per_vertex + 4 * s + k] = static_cast<int>(jv);
          prim.weights[v * prim.influences_per_vertex + 4 * s + k] =
              static_cast<float>(wsets[s]->values[4 * v + k]);
        }
  }
}

void GltfBuilder::morph_targets(const json& p, const std::string& where, Primitive& prim) {
  const std::size_t nv = prim.positions.size();
  // Morph targets: displacements added to the base before skinning.
  const json& targets = gltf::array_member(ctx_, p, "targets", where);
  for (std::size_t t = 0; t < targets.size(); ++t) {
    const std::string twhere = where + " target " + std::to_string(t);
    if (!targets[t].is_object()) ctx_.fail(twhere + " is not an object");
    MorphTarget mt;
    if (auto d = attribute(targets[t], "POSITION", twhere, 3, nv)) mt.positions = to_vec3(*d);
    if (auto d = attribute(targets[t], "NORMAL", twhere, 3, nv)) mt.normals = to_vec3(*d);
    prim.targets.push_back(std::move(mt));
  }
}

// Indices (or the implicit 0..n-1) assembled by mode; only triangle modes give faces.
void GltfBuilder::triangles(const json& p, const std::string& where, Primitive& prim) {
  const std::size_t nv = prim.positions.size();
  const std::int64_t mode = gltf::int_member(ctx_, p, "mode", 4, where);
  std::vector<std::uint32_t> idx;
  const int ia =
      gltf::index_member(ctx_, p, "indices", reader_.accessor_count(), "accessors", where);
  if (ia >= 0) {
    auto iv = reader_.read(ia, "indices of " + where);
    if (iv->width != 1 ||
        (iv->component_type != 5121 && iv->component_type != 5123 && iv->component_type != 5125))
      ctx_.fail("accessor " + std::to_string(ia) + " (indices of " + where +
                ") must be SCALAR unsigned integers");
    idx.resize(iv->count);
    for (std::size_t i = 0; i < iv->count; ++i) {
      const double x = iv->values[i];
      if (x >= static_cast<double>(nv))
        ctx_.fail("accessor " + std::to_string(ia) + " (indices of " + where + "): index " +
                  std::to_string(static_cast<std::uint64_t>(x)) + " at position " +
                  std::to_string(i) + " is out of range (" + std::to_string(nv) + " vertices)");
      idx[i] = static_cast<std::uint32_t>(x);
    }
  } else {
    idx.resize(nv);
    for (std::size_t i = 0; i < nv; ++i) idx[i] = static_cast<std::uint32_t>(i);
  }
  if (mode >= 4 && mode <= 6) {
    triangles_from_indices(ctx_, idx, static_cast<int>(mode), where, prim.triangles);
  } else {
    // Points and lines keep their vertices (the reference layout counts them) but no faces.
    static const char* names[] = {"POINTS", "LINES", "LINE_LOOP", "LINE_STRIP"};
    ctx_.warn(where + ": mode " +
              (mode >= 0 && mode < 4 ? std::string(names[mode]) : std::to_string(mode)) +
              " has no triangles; skipped (its vertices are kept)");
  }
}

void GltfBuilder::meshes() {
  const json& meshes = gltf::array_member(ctx_, doc_, "meshes", "document");
  asset_.meshes.resize(meshes.size());
  for (std::size_t m = 0; m < meshes.size(); ++m) {
    const std::string where = "mesh " + std::to_string(m);
    Mesh& mesh = asset_.meshes[m];
    mesh.name = gltf::string_member(ctx_, meshes[m], "name", "", where);
    mesh.extras = extras_text(meshes[m]);
    const json& prims = gltf::array_member(ctx_, meshes[m], "primitives", where);
    for (std::size_t p = 0; p < prims.size(); ++p)
      mesh.primitives.push_back(primitive(prims[p], where + " primitive " + std::to_string(p)));
    for (const json& w : gltf::array_member(ctx_, meshes[m], "weights", where)) {
      if (!w.is_number()) ctx_.fail(where + ".weights has a non-number");
      mesh.default_weights.push_back(w.get<double>());
    }
    const std::size_t targets = morph_target_count(mesh);
    for (const Primitive& p : mesh.primitives)
      if (p.targets.size() != targets && !p.positions.empty())
        ctx_.warn(where + ": primitives have different morph target counts");
    if (!mesh.default_weights.empty() && mesh.default_weights.size() != targets)
      ctx_.warn(where + ": " + std::to_string(mesh.default_weights.size()) +
                " default weights for " + std::to_string(targets) + " morph targets");
  }
}

void GltfBuilder::skins() {
  const json& skins = gltf::array_member(ctx_, doc_, "skins", "document");
  const std::size_t nodes = asset_.nodes.size();
  for (std::size_t s = 0; s < skins.size(); ++s) {
    const std::string where = "skin " + std::to_string(s);
    Skin skin;
    skin.name = gltf::string_member(ctx_, skins[s], "name", "", where);
    skin.extras = extras_text(skins[s]);
    const json& joints = gltf::array_member(ctx_, skins[s], "joints", where);
    if (joints.empty()) ctx_.fail(where + " has no joints");
    // Joints are distinct nodes (glTF 2.0 5.28): more joints than nodes is bad input, caught
    // before a million-entry list is walked. Fewer duplicates stay a rig check's warning.
    if (joints.size() > nodes)
      ctx_.fail(where + " lists " + std::to_string(joints.size()) +
                " joints but the file has only " + std::to_string(nodes) +
                " nodes (joints are distinct nodes)");
    for (const json& j : joints) {
      if (!j.is_number_integer() || j.get<std::int64_t>() < 0 ||
          static_cast<std::size_t>(j.get<std::int64_t>()) >= nodes)
        ctx_.fail(where + " names joint node " + j.dump() + " but the file has " +
                  std::to_string(nodes) + " nodes");
      skin.joints.push_back(j.get<int>());
    }
    skin.skeleton = gltf::index_member(ctx_, skins[s], "skeleton", nodes, "nodes", where);
    const int ibm = gltf::index_member(ctx_, skins[s], "inverseBindMatrices",
                                       reader_.accessor_count(), "accessors", where);
    if (ibm >= 0) {
      auto m = reader_.read(ibm, "inverseBindMatrices of " + where);
      if (m->width != 16)
        ctx_.fail("accessor " + std::to_string(ibm) + " (inverseBindMatrices of " + where +
                  ") is not MAT4");
      if (m->count < skin.joints.size())
        ctx_.fail("accessor " + std::to_string(ibm) + " (inverseBindMatrices of " + where +
                  ") has " + std::to_string(m->count) + " matrices for " +
                  std::to_string(skin.joints.size()) + " joints");
      for (std::size_t j = 0; j < skin.joints.size(); ++j)
        skin.inverse_bind.push_back(Eigen::Map<const Mat4>(m->values.data() + 16 * j));
    } else {
      skin.inverse_bind.assign(skin.joints.size(), Mat4::Identity());
    }
    asset_.skins.push_back(std::move(skin));
  }
}

void GltfBuilder::check_skinned_joints() {
  std::set<std::pair<int, int>> checked;  // (mesh, skin)
  for (std::size_t n = 0; n < asset_.nodes.size(); ++n) {
    const Node& node = asset_.nodes[n];
    if (node.mesh < 0 || node.skin < 0 || !checked.insert({node.mesh, node.skin}).second) continue;
    const Mesh& mesh = asset_.meshes[node.mesh];
    const int joint_count = static_cast<int>(asset_.skins[node.skin].joints.size());
    bool any_influence = false;
    for (std::size_t p = 0; p < mesh.primitives.size(); ++p) {
      const Primitive& prim = mesh.primitives[p];
      const int K = prim.influences_per_vertex;
      any_influence = any_influence || K > 0;
      bool warned = false;
      for (std::size_t i = 0; i < prim.joints.size(); ++i) {
        const int j = prim.joints[i];
        if (j < joint_count) continue;
        // A zero weight on a bad index changes nothing; a real weight would skin garbage.
        if (prim.weights[i] != 0.0f)
          ctx_.fail("mesh " + std::to_string(node.mesh) + " primitive " + std::to_string(p) +
                    " vertex " + std::to_string(i / K) + ": weights name joint " +
                    std::to_string(j) + " but skin " + std::to_string(node.skin) + " has " +
                    std::to_string(joint_count) + " joints");
        if (!warned)
          ctx_.warn("mesh " + std::to_string(node.mesh) + " primitive " + std::to_string(p) +
                    ": zero-weight influences name joint " + std::to_string(j) + " beyond skin " +
                    std::to_string(node.skin) + "'s " + std::to_string(joint_count) + " joints");
        warned = true;
      }
    }
    if (!any_influence)
      ctx_.warn("node " + std::to_string(n) + " has skin " + std::to_string(node.skin) +
                " but mesh " + std::to_string(node.mesh) +
                " has no JOINTS_0/WEIGHTS_0; its vertices stay at the bind pose");
  }
}

bool GltfBuilder::image_bytes(int image, std::vector<std::uint8_t>& bytes, std::string& mime) {
  const json& img = gltf::array_member(ctx_, doc_, "images", "document")[image];
  const std::string where = "image " + std::to_string(image);
  mime = gltf::string_member(ctx_, img, "mimeType", "", where);
  const json& views = gltf::array_member(ctx_, doc_, "bufferViews", "document");
  const int bv = gltf::index_member(ctx_, img, "bufferView", views.size(), "bufferViews", where);
  if (bv >= 0) {
    const std::string vwhere = "bufferView " + std::to_string(bv) + " (" + where + ")";
    const int b = gltf::index_member(ctx_, views[bv], "buffer", buffers_.size(), "buffers", vwhere);
    const std::int64_t off = gltf::int_member(ctx_, views[bv], "byteOffset", 0, vwhere);
    const std::int64_t len = gltf::int_member(ctx_, views[bv], "byteLength", -1, vwhere);
    if (b < 0 || off < 0 || len < 0 || static_cast<std::uint64_t>(off) > buffers_[b].size() ||
        static_cast<std::uint64_t>(len) > buffers_[b].size() - static_cast<std::uint64_t>(off))
      ctx_.fail(vwhere + ": bytes " + std::to_string(off) + ".." + std::to_string(off + len) +
                " lie outside its buffer");
    bytes.assign(buffers_[b].begin() + off, buffers_[b].begin() + off + len);
    return true;
  }
  const json* uri = gltf::find(img, "uri");
  if (!uri || !uri->is_string()) {
    ctx_.warn(where + " has neither bufferView nor uri");
    return false;
  }
  try {
    std::string data_mime;
    bytes = load_uri(ctx_, base_dir_, uri->get<std::string>(), where, &data_mime);
    if (mime.empty()) mime = data_mime;
  } catch (const IoError& e) {
    // A missing texture leaves a usable rig: say so and go on without it.
    ctx_.warn(e.what());
    return false;
  }
  return true;
}

// Textures with their images, each image decoded once however many textures use it.
void GltfBuilder::read_textures() {
  const json& textures = gltf::array_member(ctx_, doc_, "textures", "document");
  const std::size_t images = gltf::array_member(ctx_, doc_, "images", "document").size();
  std::map<int, Texture> decoded;  // image -> texture data, decoded once
  asset_.textures.resize(textures.size());
  for (std::size_t t = 0; t < textures.size(); ++t) {
    const std::string where = "texture " + std::to_string(t);
    int src = gltf::index_member(ctx_, textures[t], "source", images, "images", where);
    if (src < 0)
      if (const json* ext = gltf::find(textures[t], "extensions"))
        for (const auto& [name, e] : ext->items())
          if (src < 0 && gltf::find(e, "source"))
            src = gltf::index_member(ctx_, e, "source", images, "images",
                                     format("%s %s", where.c_str(), name.c_str()));
    Texture& tex = asset_.textures[t];
    tex.name = gltf::string_member(ctx_, textures[t], "name", "", where);
    if (src < 0) {
      ctx_.warn(where + " has no image source");
      continue;
    }
    auto it = decoded.find(src);
    if (it == decoded.end()) {
      Texture d;
      std::vector<std::uint8_t> encoded;
      if (image_bytes(src, encoded, d.mime_type)) {
        d.encoded = share_bytes(std::move(encoded));
        const std::string sniffed = sniff_image_mime(d.encoded->data(), d.encoded->size());
        if (d.mime_type.empty()) d.mime_type = sniffed;
        std::string error;
        if (options_.decode_textures &&
            !decode_image_rgba(d.encoded->data(), d.encoded->size(), d, error))
          ctx_.warn("image " + std::to_string(src) + " (" +
                    (d.mime_type.empty() ? "unknown type" : d.mime_type) +
                    ") cannot be decoded: " + error);
      }
      it = decoded.emplace(src, std::move(d)).first;
    }
    const std::string own_name = tex.name;
    tex = it->second;
    // Unnamed textures take their image's name.
    tex.name =
        own_name.empty()
            ? gltf::string_member(ctx_, gltf::array_member(ctx_, doc_, "images", "document")[src],
                                  "name", "", "image " + std::to_string(src))
            : own_name;
  }
}

// Materials after textures: a material names its base colour texture by index.
void GltfBuilder::read_materials() {
  const std::size_t textures = gltf::array_member(ctx_, doc_, "textures", "document").size();
  const json& materials = gltf::array_member(ctx_, doc_, "materials", "document");
  for (std::size_t m = 0; m < materials.size(); ++m) {
    const std::string where = "material " + std::to_string(m);
    Material mat;
    mat.name = gltf::string_member(ctx_, materials[m], "name", "", where);
    mat.double_sided = gltf::bool_member(ctx_, materials[m], "doubleSided", false, where);
    mat.extras = extras_text(materials[m]);
    mat.metallic_factor = mat.roughness_factor = 1.0;  // glTF's defaults when absent
    const std::vector<double> emissive =
        gltf::number_array(ctx_, materials[m], "emissiveFactor", 3, where);
    if (!emissive.empty()) mat.emissive_factor = Vec3(emissive[0], emissive[1], emissive[2]);
    mat.alpha_mode = gltf::string_member(ctx_, materials[m], "alphaMode", "OPAQUE", where);
    mat.alpha_cutoff = gltf::number_member(ctx_, materials[m], "alphaCutoff", 0.5, where);
    if (const json* pbr = gltf::find(materials[m], "pbrMetallicRoughness")) {
      const std::string pwhere = where + ".pbrMetallicRoughness";
      mat.metallic_factor = gltf::number_member(ctx_, *pbr, "metallicFactor", 1.0, pwhere);
      mat.roughness_factor = gltf::number_member(ctx_, *pbr, "roughnessFactor", 1.0, pwhere);
      const std::vector<double> f =
          gltf::number_array(ctx_, *pbr, "baseColorFactor", 4, where + ".pbrMetallicRoughness");
      if (!f.empty()) mat.base_color_factor = Vec4(f[0], f[1], f[2], f[3]);
      if (const json* bct = gltf::find(*pbr, "baseColorTexture")) {
        const std::string bwhere = where + ".baseColorTexture";
        mat.base_color_texture =
            gltf::index_member(ctx_, *bct, "index", textures, "textures", bwhere);
        const std::int64_t set = gltf::int_member(ctx_, *bct, "texCoord", 0, bwhere);
        if (set < 0 || set > 255)
          ctx_.fail(bwhere + ".texCoord " + std::to_string(set) + " is not a TEXCOORD set");
        mat.base_color_texcoord = static_cast<int>(set);
        if (gltf::find(*bct, "extensions") &&
            gltf::find((*bct)["extensions"], "KHR_texture_transform"))
          ctx_.warn(bwhere + ": KHR_texture_transform is ignored");
      }
    }
    asset_.materials.push_back(std::move(mat));
  }
}

void GltfBuilder::materials_and_textures() {
  read_textures();
  read_materials();
}

void GltfBuilder::animations() {
  const json& anims = gltf::array_member(ctx_, doc_, "animations", "document");
  for (std::size_t a = 0; a < anims.size(); ++a) {
    const std::string where = "animation " + std::to_string(a);
    Clip clip;
    clip.name =
        gltf::string_member(ctx_, anims[a], "name", "animation_" + std::to_string(a), where);
    clip.extras = extras_text(anims[a]);
    const json& samplers = gltf::array_member(ctx_, anims[a], "samplers", where);
    const json& channels = gltf::array_member(ctx_, anims[a], "channels", where);
    // Components per sampler follow from what its channels animate.
    std::vector<int> components(samplers.size(), 0);
    for (std::size_t c = 0; c < channels.size(); ++c) {
      int comp = 0;
      const auto ch =
          channel(channels[c], where + " channel " + std::to_string(c), samplers.size(), comp);
      if (!ch) continue;
      const int s = ch->sampler;
      if (components[s] != 0 && components[s] != comp)
        ctx_.fail(where + " sampler " + std::to_string(s) + " drives channels of different widths");
      components[s] = comp;
      clip.channels.push_back(*ch);
    }
    for (std::size_t s = 0; s < samplers.size(); ++s) {
      AnimationSampler smp =
          sampler(samplers[s], where + " sampler " + std::to_string(s), components[s]);
      if (!smp.input.empty()) clip.duration = std::max(clip.duration, smp.input.back());
      clip.samplers.push_back(std::move(smp));
    }
    asset_.clips.push_back(std::move(clip));
  }
}

// One channel: its node, sampler and path, and in comp the width its sampler's values have;
// nullopt (after a warning) for a channel that is skipped.
std::optional<AnimationChannel> GltfBuilder::channel(const json& c, const std::string& cwhere,
                                                     std::size_t samplers, int& comp) {
  const int s =
      gltf::index_member(ctx_, c, "sampler", samplers, "samplers in the animation", cwhere);
  if (s < 0) ctx_.fail(cwhere + " has no sampler");
  const json* target = gltf::find(c, "target");
  if (!target) ctx_.fail(cwhere + " has no target");
  const int node =
      gltf::index_member(ctx_, *target, "node", asset_.nodes.size(), "nodes", cwhere + ".target");
  const std::string path = gltf::string_member(ctx_, *target, "path", "", cwhere + ".target");
  if (node < 0) {
    ctx_.warn(cwhere + " has no target node (extension?); skipped");
    return std::nullopt;
  }
  AnimationChannel ch;
  ch.node = node;
  ch.sampler = s;
  if (path == "translation")
    ch.path = ChannelPath::Translation, comp = 3;
  else if (path == "rotation")
    ch.path = ChannelPath::Rotation, comp = 4;
  else if (path == "scale")
    ch.path = ChannelPath::Scale, comp = 3;
  else if (path == "weights")
    ch.path = ChannelPath::Weights, comp = morph_weight_count(node, cwhere);
  else {
    ctx_.warn(cwhere + ": path '" + path + "' is not supported; skipped");
    return std::nullopt;
  }
  if (asset_.nodes[node].has_matrix && ch.path != ChannelPath::Weights)
    ctx_.warn(cwhere + " animates node " + std::to_string(node) + ", which is given by a matrix");
  return ch;
}

// Morph weights per key of a weights channel on `node`: its mesh's largest target count.
int GltfBuilder::morph_weight_count(int node, const std::string& cwhere) {
  const int mesh = asset_.nodes[node].mesh;
  if (mesh < 0)
    ctx_.fail(cwhere + " animates morph weights of node " + std::to_string(node) +
              ", which has no mesh");
  const std::size_t targets = morph_target_count(asset_.meshes[mesh]);
  if (targets == 0)
    ctx_.fail(cwhere + " animates morph weights of mesh " + std::to_string(mesh) +
              ", which has no targets");
  return static_cast<int>(targets);
}

// A sampler's key times (finite, not decreasing) and values; `components` is what its
// channels need (0: none drives it, its accessor's width stands).
AnimationSampler GltfBuilder::sampler(const json& js, const std::string& swhere, int components) {
  AnimationSampler smp;
  const std::string interp = gltf::string_member(ctx_, js, "interpolation", "LINEAR", swhere);
  if (interp == "LINEAR")
    smp.interpolation = Interpolation::Linear;
  else if (interp == "STEP")
    smp.interpolation = Interpolation::Step;
  else if (interp == "CUBICSPLINE")
    smp.interpolation = Interpolation::CubicSpline;
  else
    ctx_.fail(swhere + ": interpolation '" + interp + "' is not LINEAR, STEP or CUBICSPLINE");
  const int in =
      gltf::index_member(ctx_, js, "input", reader_.accessor_count(), "accessors", swhere);
  const int out =
      gltf::index_member(ctx_, js, "output", reader_.accessor_count(), "accessors", swhere);
  if (in < 0 || out < 0) ctx_.fail(swhere + " needs input and output");
  auto iv = reader_.read(in, "input of " + swhere);
  auto ov = reader_.read(out, "output of " + swhere);
  if (iv->width != 1)
    ctx_.fail("accessor " + std::to_string(in) + " (input of " + swhere + ") is not SCALAR");
  smp.input = iv->values;
  for (std::size_t k = 0; k < smp.input.size(); ++k)
    if (!std::isfinite(smp.input[k]))
      ctx_.fail("accessor " + std::to_string(in) + " (input of " + swhere + "): key time " +
                std::to_string(k) + " is not finite");
  for (std::size_t k = 1; k < smp.input.size(); ++k)
    if (smp.input[k] < smp.input[k - 1])
      ctx_.fail("accessor " + std::to_string(in) + " (input of " + swhere +
                "): key times decrease at key " + std::to_string(k));
  const int comp = components != 0 ? components : ov->width;
  const std::size_t per_key = smp.interpolation == Interpolation::CubicSpline ? 3 : 1;
  if (ov->values.size() != smp.input.size() * per_key * static_cast<std::size_t>(comp))
    ctx_.fail("accessor " + std::to_string(out) + " (output of " + swhere + ") has " +
              std::to_string(ov->values.size()) + " values, expected " +
              std::to_string(smp.input.size()) + " keys x " + std::to_string(per_key) + " x " +
              std::to_string(comp) + " components");
  if (smp.interpolation == Interpolation::CubicSpline && smp.input.size() < 2)
    ctx_.warn(swhere + ": CUBICSPLINE with fewer than two keys");
  smp.output = ov->values;
  smp.components = comp;
  return smp;
}

void GltfBuilder::scene() {
  const json& scenes = gltf::array_member(ctx_, doc_, "scenes", "document");
  int s = gltf::index_member(ctx_, doc_, "scene", scenes.size(), "scenes", "document");
  if (s < 0 && !scenes.empty()) s = 0;
  if (s < 0) {
    for (std::size_t n = 0; n < asset_.nodes.size(); ++n)
      if (asset_.nodes[n].parent < 0) asset_.roots.push_back(static_cast<int>(n));
    return;
  }
  const std::string where = "scene " + std::to_string(s);
  asset_.scene_name = gltf::string_member(ctx_, scenes[s], "name", "", where);
  asset_.scene_extras = extras_text(scenes[s]);
  for (const json& n : gltf::array_member(ctx_, scenes[s], "nodes", where)) {
    if (!n.is_number_integer() || n.get<std::int64_t>() < 0 ||
        static_cast<std::size_t>(n.get<std::int64_t>()) >= asset_.nodes.size())
      ctx_.fail(where + " names node " + n.dump() + " but the file has " +
                std::to_string(asset_.nodes.size()) + " nodes");
    const int i = n.get<int>();
    if (asset_.nodes[i].parent >= 0)
      ctx_.fail(where + " lists node " + std::to_string(i) + ", which has a parent, as a root");
    asset_.roots.push_back(i);
  }
}

}  // namespace

RiggedAsset read_gltf_bytes(const std::vector<std::uint8_t>& bytes,
                            const std::filesystem::path& base_dir, const std::string& name,
                            const GltfReadOptions& options) {
  RiggedAsset asset;
  asset.source = name;
  Context ctx{name, &asset.warnings};
  Container c = parse_container(ctx, bytes);
  const json& doc = c.doc;
  if (!doc.is_object()) ctx.fail("the glTF JSON is not an object");
  try {
    if (const json* a = gltf::find(doc, "asset")) {
      const std::string version = gltf::string_member(ctx, *a, "version", "", "asset");
      if (version.empty() || version[0] != '2')
        ctx.fail("glTF version '" + version + "' is not supported (only 2.x)");
      asset.copyright = gltf::string_member(ctx, *a, "copyright", "", "asset");
      asset.generator = gltf::string_member(ctx, *a, "generator", "", "asset");
      asset.asset_extras = extras_text(*a);
    } else {
      ctx.warn("no asset object (glTF requires asset.version)");
    }
    for (const json& e : gltf::array_member(ctx, doc, "extensionsRequired", "document"))
      if (!e.is_string() || !supported_extensions().count(e.get<std::string>()))
        ctx.fail("requires extension " + e.dump() + ", which a3syn does not support");
    for (const json& e : gltf::array_member(ctx, doc, "extensionsUsed", "document"))
      if (e.is_string() && !supported_extensions().count(e.get<std::string>()))
        ctx.warn("extension " + e.get<std::string>() + " is used but ignored");

    const std::vector<std::vector<std::uint8_t>> buffers = load_buffers(ctx, doc, c, base_dir);
    AccessorReader reader(ctx, doc, buffers);
    read_nodes(ctx, doc, asset);
    GltfBuilder b(ctx, doc, reader, asset, base_dir, buffers, options);
    b.meshes();
    b.skins();
    b.check_skinned_joints();
    b.materials_and_textures();
    b.animations();
    b.scene();
  } catch (const json::exception& e) {
    // Type surprises the checked accessors did not anticipate still name the file.
    ctx.fail(std::string("malformed glTF: ") + e.what());
  }
  return asset;
}

RiggedAsset read_gltf(const std::filesystem::path& path, const GltfReadOptions& options) {
  const std::vector<std::uint8_t> bytes = read_file_bytes(path);
  return read_gltf_bytes(bytes,
                         path.has_parent_path() ? path.parent_path() : std::filesystem::path("."),
                         path.string(), options);
}

}  // namespace a3syn
