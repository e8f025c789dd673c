#include "a3syn/asset/gltf_accessor.h"

#include <algorithm>
#include <cstring>

namespace a3syn::gltf {

namespace {

int component_size(int type) {
  switch (type) {
    case 5120:
    case 5121:
      return 1;
    case 5122:
    case 5123:
      return 2;
    case 5125:
    case 5126:
      return 4;
    default:
      return 0;
  }
}

// Element shape of an accessor type: rows x columns (vectors have one column).
bool type_shape(const std::string& type, int& rows, int& cols) {
  cols = 1;
  if (type == "SCALAR")
    rows = 1;
  else if (type == "VEC2")
    rows = 2;
  else if (type == "VEC3")
    rows = 3;
  else if (type == "VEC4")
    rows = 4;
  else if (type == "MAT2")
    rows = cols = 2;
  else if (type == "MAT3")
    rows = cols = 3;
  else if (type == "MAT4")
    rows = cols = 4;
  else
    return false;
  return true;
}

template <typename T>
double load(const std::uint8_t* p) {
  T v;
  std::memcpy(&v, p, sizeof(T));
  return static_cast<double>(v);
}

double load_component(const std::uint8_t* p, int type) {
  switch (type) {
    case 5120:
      return load<std::int8_t>(p);
    case 5121:
      return load<std::uint8_t>(p);
    case 5122:
      return load<std::int16_t>(p);
    case 5123:
      return load<std::uint16_t>(p);
    case 5125:
      return load<std::uint32_t>(p);
    default:
      return load<float>(p);
  }
}

// glTF 2.0 section 3.11: signed values map with max(c / MAX, -1).
double normalize(double c, int type) {
  switch (type) {
    case 5120:
      return std::max(c / 127.0, -1.0);
    case 5121:
      return c / 255.0;
    case 5122:
      return std::max(c / 32767.0, -1.0);
    case 5123:
      return c / 65535.0;
    case 5125:
      return c / 4294967295.0;
    default:
      return c;
  }
}

// Where an accessor's bytes come from, and how a failure about it is worded.
struct Source {
  const Context& ctx;
  const json& buffer_views;
  const std::vector<std::vector<std::uint8_t>>& buffers;
  std::string where;  //!< "accessor 3 (POSITION of mesh 0 primitive 2)"

  [[noreturn]] void fail(const std::string& what) const { ctx.fail(where + ": " + what); }
};

// Element layout: shape, component size and matrix columns padded to 4 bytes.
struct Layout {
  int component_type = 0;
  int rows = 0, cols = 0, csize = 0, width = 0;
  bool normalized = false;
  std::size_t col_stride = 0, elem_size = 0;
};

// Bytes [offset, offset + length) of a bufferView, checked against its buffer.
struct ViewBytes {
  const std::uint8_t* data = nullptr;
  std::size_t length = 0, stride = 0;
};

ViewBytes view_bytes(const Source& s, int bv, const std::string& what) {
  const json& view = s.buffer_views[bv];
  const std::string vwhere = "bufferView " + std::to_string(bv);
  const int b = index_member(s.ctx, view, "buffer", s.buffers.size(), "buffers", vwhere, -1);
  if (b < 0) s.ctx.fail(vwhere + ": buffer is missing");
  const std::int64_t off = int_member(s.ctx, view, "byteOffset", 0, vwhere);
  const std::int64_t len = int_member(s.ctx, view, "byteLength", -1, vwhere);
  const std::int64_t str = int_member(s.ctx, view, "byteStride", 0, vwhere);
  const std::size_t have = s.buffers[b].size();
  if (off < 0 || len < 0 || static_cast<std::uint64_t>(off) > have ||
      static_cast<std::uint64_t>(len) > have - static_cast<std::size_t>(off))
    s.fail(what + " bufferView " + std::to_string(bv) + " (bytes " + std::to_string(off) + ".." +
           std::to_string(off + len) + ") lies outside buffer " + std::to_string(b) + " (" +
           std::to_string(have) + " bytes)");
  if (str != 0 && (str < 4 || str > 252))
    s.fail("bufferView " + std::to_string(bv) + " byteStride " + std::to_string(str) +
           " is outside 4..252");
  return {s.buffers[b].data() + off, static_cast<std::size_t>(len), static_cast<std::size_t>(str)};
}

// Range check of `n` elements of `size` bytes at `offset` with `stride` inside `length`.
void check_range(const Source& s, const std::string& what, std::size_t offset, std::size_t n,
                 std::size_t stride, std::size_t size, std::size_t length) {
  if (n == 0) return;
  // No overflow: count is capped at 2^32 by read_dense and stride at 252.
  const std::uint64_t end = std::uint64_t{offset} + (std::uint64_t{n} - 1) * stride + size;
  if (end > length)
    s.fail(what + " needs bytes " + std::to_string(offset) + ".." + std::to_string(end) + " (" +
           std::to_string(n) + " elements of " + std::to_string(size) + " bytes, stride " +
           std::to_string(stride) + ") but its bufferView has " + std::to_string(length) +
           " bytes");
}

// n elements `stride` bytes apart from `base` into dst (n * width doubles); all bounds were
// checked by the caller. Tight float vectors, the common case, take the memcpy path.
void decode_elements(const Layout& l, const std::uint8_t* base, std::size_t n, std::size_t stride,
                     double* dst) {
  if (l.component_type == 5126 && l.cols == 1 && !l.normalized) {
    for (std::size_t e = 0; e < n; ++e) {
      float f[4];
      std::memcpy(f, base + e * stride, sizeof(float) * l.rows);
      for (int r = 0; r < l.rows; ++r) dst[e * l.width + r] = f[r];
    }
    return;
  }
  for (std::size_t e = 0; e < n; ++e)
    for (int c = 0; c < l.cols; ++c)
      for (int r = 0; r < l.rows; ++r) {
        const double v =
            load_component(base + e * stride + c * l.col_stride + r * l.csize, l.component_type);
        dst[e * l.width + c * l.rows + r] = l.normalized ? normalize(v, l.component_type) : v;
      }
}

// componentType, type, normalized and count of the accessor: its layout, and out's header.
Layout accessor_layout(const Source& s, const json& acc, bool force_normalized,
                       AccessorValues& out) {
  Layout l;
  out.component_type = static_cast<int>(int_member(s.ctx, acc, "componentType", 0, s.where));
  l.component_type = out.component_type;
  l.csize = component_size(out.component_type);
  if (l.csize == 0)
    s.fail("componentType " + std::to_string(out.component_type) + " is not a glTF component type");
  const std::string type = string_member(s.ctx, acc, "type", "", s.where);
  if (!type_shape(type, l.rows, l.cols)) s.fail("type '" + type + "' is not a glTF accessor type");
  out.width = l.width = l.rows * l.cols;
  const bool is_int = out.component_type != 5126;
  out.normalized =
      is_int && (bool_member(s.ctx, acc, "normalized", false, s.where) || force_normalized);
  l.normalized = out.normalized;
  const std::int64_t count = int_member(s.ctx, acc, "count", -1, s.where);
  if (count < 0) s.fail("count is missing or negative");
  // Matrix columns start on 4-byte boundaries (glTF 2.0 section 3.6.2.4).
  const std::size_t col_bytes =
      static_cast<std::size_t>(l.rows) * static_cast<std::size_t>(l.csize);
  l.col_stride = l.cols > 1 ? (col_bytes + 3) / 4 * 4 : col_bytes;
  l.elem_size = l.col_stride * static_cast<std::size_t>(l.cols);
  out.count = static_cast<std::size_t>(count);
  return l;
}

// The accessor's own bufferView into out.values (zeros without one: sparse may fill in).
void read_dense(const Source& s, const json& acc, const Layout& l, AccessorValues& out) {
  const int bv =
      index_member(s.ctx, acc, "bufferView", s.buffer_views.size(), "bufferViews", s.where, -1);
  const std::int64_t acc_offset = int_member(s.ctx, acc, "byteOffset", 0, s.where);
  if (acc_offset < 0) s.fail("byteOffset is negative");
  if (bv < 0 && acc_offset != 0) s.fail("byteOffset without a bufferView");
  if (out.count > (std::size_t{1} << 32))
    s.fail("count " + std::to_string(out.count) + " is implausibly large");
  // Without a bufferView nothing bounds the count by the file's size; a sparse morph target
  // of 16 M vertices is already far beyond any rig.
  if (bv < 0 && out.count > (std::size_t{1} << 24))
    s.fail("count " + std::to_string(out.count) + " without a bufferView is implausibly large");
  if (bv < 0) {
    out.values.assign(out.count * out.width, 0.0);
    return;
  }
  ViewBytes view = view_bytes(s, bv, "its");
  if (view.stride == 0) view.stride = l.elem_size;
  if (view.stride < l.elem_size)
    s.fail("bufferView " + std::to_string(bv) + " byteStride " + std::to_string(view.stride) +
           " is smaller than one element (" + std::to_string(l.elem_size) + " bytes)");
  // Checked before allocating: the count is now bounded by real bytes.
  check_range(s, "reading it", static_cast<std::size_t>(acc_offset), out.count, view.stride,
              l.elem_size, view.length);
  out.values.resize(out.count * out.width);
  if (out.count > 0)
    decode_elements(l, view.data + acc_offset, out.count, view.stride, out.values.data());
}

// glTF sparse substitution: indices and values each in a tightly packed bufferView.
void apply_sparse(const Source& s, const json& sparse, const Layout& l, AccessorValues& out) {
  const std::string swhere = s.where + ".sparse";
  const std::int64_t scount = int_member(s.ctx, sparse, "count", -1, swhere);
  if (scount < 1 || static_cast<std::size_t>(scount) > out.count)
    s.fail("sparse.count " + std::to_string(scount) + " must be between 1 and the accessor count " +
           std::to_string(out.count));
  const std::size_t n = static_cast<std::size_t>(scount);
  const json* idx = find(sparse, "indices");
  const json* val = find(sparse, "values");
  if (!idx || !val) s.fail("sparse needs both indices and values");
  const int ibv = index_member(s.ctx, *idx, "bufferView", s.buffer_views.size(), "bufferViews",
                               swhere + ".indices", -1);
  const int vbv = index_member(s.ctx, *val, "bufferView", s.buffer_views.size(), "bufferViews",
                               swhere + ".values", -1);
  if (ibv < 0 || vbv < 0) s.fail("sparse indices and values need a bufferView each");
  const int itype =
      static_cast<int>(int_member(s.ctx, *idx, "componentType", 0, swhere + ".indices"));
  if (itype != 5121 && itype != 5123 && itype != 5125)
    s.fail("sparse.indices.componentType " + std::to_string(itype) +
           " is not an unsigned integer type");
  const std::int64_t ioff = int_member(s.ctx, *idx, "byteOffset", 0, swhere + ".indices");
  const std::int64_t voff = int_member(s.ctx, *val, "byteOffset", 0, swhere + ".values");
  if (ioff < 0 || voff < 0) s.fail("sparse byteOffset is negative");
  const ViewBytes iview = view_bytes(s, ibv, "sparse indices");
  const ViewBytes vview = view_bytes(s, vbv, "sparse values");
  const std::size_t isize = static_cast<std::size_t>(component_size(itype));
  check_range(s, "sparse indices", static_cast<std::size_t>(ioff), n, isize, isize, iview.length);
  check_range(s, "sparse values", static_cast<std::size_t>(voff), n, l.elem_size, l.elem_size,
              vview.length);
  std::vector<double> subst(n * out.width);
  decode_elements(l, vview.data + voff, n, l.elem_size, subst.data());
  for (std::size_t k = 0; k < n; ++k) {
    const double di = load_component(iview.data + ioff + k * isize, itype);
    const std::size_t i = static_cast<std::size_t>(di);
    if (i >= out.count)
      s.fail("sparse index " + std::to_string(i) + " (entry " + std::to_string(k) +
             ") is not below count " + std::to_string(out.count));
    std::copy(subst.begin() + k * out.width, subst.begin() + (k + 1) * out.width,
              out.values.begin() + i * out.width);
  }
}

}  // namespace

AccessorReader::AccessorReader(const Context& ctx, const json& doc,
                               const std::vector<std::vector<std::uint8_t>>& buffers)
    : ctx_(ctx), buffers_(buffers) {
  accessors_ = &array_member(ctx, doc, "accessors", "document");
  buffer_views_ = &array_member(ctx, doc, "bufferViews", "document");
  cache_.resize(accessors_->size());
}

std::shared_ptr<const AccessorValues> AccessorReader::read(int index, const std::string& usage,
                                                           bool force_normalized) {
  if (index < 0 || static_cast<std::size_t>(index) >= accessors_->size())
    ctx_.fail("accessor " + std::to_string(index) + " (" + usage +
              ") does not exist: the file has " + std::to_string(accessors_->size()) +
              " accessors");
  if (!force_normalized && cache_[index]) return cache_[index];
  auto values = std::make_shared<const AccessorValues>(decode(index, usage, force_normalized));
  if (!force_normalized) cache_[index] = values;
  return values;
}

AccessorValues AccessorReader::decode(int index, const std::string& usage,
                                      bool force_normalized) const {
  const json& acc = (*accessors_)[index];
  const Source s{ctx_, *buffer_views_, buffers_,
                 "accessor " + std::to_string(index) + " (" + usage + ")"};
  if (!acc.is_object()) s.fail("is not an object");
  AccessorValues out;
  const Layout l = accessor_layout(s, acc, force_normalized, out);
  read_dense(s, acc, l, out);
  if (const json* sparse = find(acc, "sparse")) apply_sparse(s, *sparse, l, out);
  return out;
}

}  // namespace a3syn::gltf
