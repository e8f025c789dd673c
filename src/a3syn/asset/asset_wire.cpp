#include "a3syn/asset/asset_wire.h"

#include <cstring>
#include <type_traits>

#include "a3syn/core/errors.h"

namespace a3syn {

namespace {

// Version 1 of the layout; a parent and child are the same binary, the tag catches bytes that
// are not an encoding at all.
constexpr char kMagic[8] = {'a', '3', 's', 'y', 'n', 'A', 'W', '1'};

template <typename T>
constexpr bool kPlain = std::is_arithmetic_v<T>;

// Eigen's fixed-size vectors and matrices and Quat: their coefficients, as stored.
template <typename T>
concept FixedEigen = requires(T t) {
  t.data();
  T::SizeAtCompileTime;
};

// Vectors of these travel as one block of bytes (positions, indices, weights).
template <typename T>
constexpr bool bulk() {
  if constexpr (kPlain<T>) {
    return true;
  } else if constexpr (FixedEigen<T>) {
    return sizeof(T) == sizeof(typename T::Scalar) * T::SizeAtCompileTime;
  } else {
    return false;
  }
}

// The one list of what travels (below), declared before the readers that recurse into it.
template <typename IO>
void fields(IO& io, Texture& t);
template <typename IO>
void fields(IO& io, Material& m);
template <typename IO>
void fields(IO& io, MorphTarget& t);
template <typename IO>
void fields(IO& io, Primitive& p);
template <typename IO>
void fields(IO& io, Mesh& m);
template <typename IO>
void fields(IO& io, Node& n);
template <typename IO>
void fields(IO& io, Skin& s);
template <typename IO>
void fields(IO& io, AnimationSampler& s);
template <typename IO>
void fields(IO& io, AnimationChannel& c);
template <typename IO>
void fields(IO& io, Clip& c);
template <typename IO>
void fields(IO& io, RiggedAsset& a);

class Writer {
 public:
  std::vector<std::uint8_t> bytes;

  template <typename T>
  requires kPlain<T>
  void operator()(const T& v) { raw(&v, sizeof v); }
  template <typename T>
  requires std::is_enum_v<T>
  void operator()(const T& v) { (*this)(static_cast<std::uint8_t>(v)); }
  template <FixedEigen T>
  void operator()(const T& v) {
    raw(v.data(), sizeof(typename T::Scalar) * T::SizeAtCompileTime);
  }
  void operator()(const Quat& q) { raw(q.coeffs().data(), 4 * sizeof(double)); }
  void operator()(const std::string& s) {
    (*this)(static_cast<std::uint64_t>(s.size()));
    raw(s.data(), s.size());
  }
  void operator()(const std::filesystem::path& p) { (*this)(p.string()); }
  void operator()(const SharedBytes& b) {
    (*this)(static_cast<std::uint64_t>(b->size()));
    raw(b->data(), b->size());
  }
  template <typename T>
  void operator()(const std::vector<T>& v) {
    (*this)(static_cast<std::uint64_t>(v.size()));
    if constexpr (bulk<T>()) {
      raw(v.data(), v.size() * sizeof(T));
    } else {
      for (const T& e : v) (*this)(e);
    }
  }
  template <typename T>
  requires requires(Writer& w, T& t) { fields(w, t); }
  void operator()(const T& v) {
    fields(*this, const_cast<T&>(v));  // fields() only reads through a Writer
  }

 private:
  void raw(const void* p, std::size_t n) {
    const auto* b = static_cast<const std::uint8_t*>(p);
    bytes.insert(bytes.end(), b, b + n);
  }
};

class Reader {
 public:
  Reader(const std::uint8_t* data, std::size_t size, const std::string& name)
      : at_(data), left_(size), name_(name) {}

  template <typename T>
  requires kPlain<T>
  void operator()(T& v) { raw(&v, sizeof v); }
  template <typename T>
  requires std::is_enum_v<T>
  void operator()(T& v) {
    std::uint8_t u = 0;
    (*this)(u);
    if (u > static_cast<std::uint8_t>(last_enum(v))) fail("an enumeration value out of range");
    v = static_cast<T>(u);
  }
  template <FixedEigen T>
  void operator()(T& v) {
    raw(v.data(), sizeof(typename T::Scalar) * T::SizeAtCompileTime);
  }
  void operator()(Quat& q) { raw(q.coeffs().data(), 4 * sizeof(double)); }
  void operator()(std::string& s) {
    const std::size_t n = count(1);
    s.assign(reinterpret_cast<const char*>(at_), n);
    skip(n);
  }
  void operator()(std::filesystem::path& p) {
    std::string s;
    (*this)(s);
    p = s;
  }
  void operator()(SharedBytes& b) {
    const std::size_t n = count(1);
    b = share_bytes(std::vector<std::uint8_t>(at_, at_ + n));
    skip(n);
  }
  template <typename T>
  void operator()(std::vector<T>& v) {
    if constexpr (bulk<T>()) {
      const std::size_t n = count(sizeof(T));
      v.resize(n);
      raw(v.data(), n * sizeof(T));
    } else {
      // One element at a time: a count the bytes cannot hold ends at the bytes' end, having
      // allocated no more than what arrived.
      std::uint64_t n = 0;
      (*this)(n);
      v.clear();
      for (std::uint64_t i = 0; i < n; ++i) {
        if (left_ == 0) fail("a count beyond the end");
        (*this)(v.emplace_back());
      }
    }
  }
  template <typename T>
  requires requires(Reader& r, T& t) { fields(r, t); }
  void operator()(T& v) { fields(*this, v); }

  void expect_magic() {
    char m[sizeof kMagic];
    raw(m, sizeof m);
    if (std::memcmp(m, kMagic, sizeof m) != 0) fail("not an encoded asset");
  }
  void expect_end() const {
    if (left_ != 0) fail(std::to_string(left_) + " bytes after the end");
  }

 private:
  static Interpolation last_enum(Interpolation) { return Interpolation::CubicSpline; }
  static ChannelPath last_enum(ChannelPath) { return ChannelPath::Weights; }

  std::size_t count(std::size_t element_size) {
    std::uint64_t n = 0;
    (*this)(n);
    if (n > left_ / element_size) fail("a count beyond the end");
    return static_cast<std::size_t>(n);
  }
  void raw(void* p, std::size_t n) {
    if (n > left_) fail("truncated");
    if (n) std::memcpy(p, at_, n);
    skip(n);
  }
  void skip(std::size_t n) {
    at_ += n;
    left_ -= n;
  }
  [[noreturn]] void fail(const std::string& what) const {
    throw InvalidInput(name_ + ": the imported asset came back malformed (" + what + ")");
  }

  const std::uint8_t* at_;
  std::size_t left_;
  const std::string& name_;
};

// What travels, for both directions (IO is Writer or Reader).
template <typename IO>
void fields(IO& io, Texture& t) {
  io(t.name), io(t.width), io(t.height), io(t.rgba), io(t.mime_type), io(t.encoded);
}
template <typename IO>
void fields(IO& io, Material& m) {
  io(m.name), io(m.base_color_factor), io(m.base_color_texture), io(m.base_color_texcoord);
  io(m.double_sided), io(m.metallic_factor), io(m.roughness_factor), io(m.emissive_factor);
  io(m.alpha_mode), io(m.alpha_cutoff), io(m.extras);
}
template <typename IO>
void fields(IO& io, MorphTarget& t) {
  io(t.positions), io(t.normals);
}
template <typename IO>
void fields(IO& io, Primitive& p) {
  io(p.positions), io(p.normals), io(p.texcoords), io(p.colors), io(p.triangles);
  io(p.influences_per_vertex), io(p.joints), io(p.weights), io(p.targets), io(p.material);
}
template <typename IO>
void fields(IO& io, Mesh& m) {
  io(m.name), io(m.primitives), io(m.default_weights), io(m.extras);
}
template <typename IO>
void fields(IO& io, Node& n) {
  io(n.name), io(n.parent), io(n.children), io(n.translation), io(n.rotation), io(n.scale);
  io(n.has_matrix), io(n.matrix), io(n.mesh), io(n.skin), io(n.weights), io(n.extras);
}
template <typename IO>
void fields(IO& io, Skin& s) {
  io(s.name), io(s.joints), io(s.inverse_bind), io(s.skeleton), io(s.extras);
}
template <typename IO>
void fields(IO& io, AnimationSampler& s) {
  io(s.input), io(s.output), io(s.components), io(s.interpolation);
}
template <typename IO>
void fields(IO& io, AnimationChannel& c) {
  io(c.node), io(c.path), io(c.sampler);
}
template <typename IO>
void fields(IO& io, Clip& c) {
  io(c.name), io(c.samplers), io(c.channels), io(c.duration), io(c.extras);
}
template <typename IO>
void fields(IO& io, RiggedAsset& a) {
  io(a.source), io(a.nodes), io(a.roots), io(a.meshes), io(a.skins), io(a.materials);
  io(a.textures), io(a.clips), io(a.warnings), io(a.copyright), io(a.generator);
  io(a.scene_name), io(a.asset_extras), io(a.scene_extras);
}

}  // namespace

std::vector<std::uint8_t> encode_asset(const RiggedAsset& asset) {
  Writer w;
  w.bytes.assign(kMagic, kMagic + sizeof kMagic);
  w(asset);
  return std::move(w.bytes);
}

RiggedAsset decode_asset(const std::uint8_t* data, std::size_t size, const std::string& name) {
  Reader r(data, size, name);
  r.expect_magic();
  RiggedAsset asset;
  r(asset);
  r.expect_end();
  return asset;
}

}  // namespace a3syn
