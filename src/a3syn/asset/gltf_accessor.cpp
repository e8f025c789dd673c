#include "a3syn/asset/gltf_accessor.h"

#include <algorithm>
#include <cstring>

namespace a3syn::gltf {

namespace {

int component_size(int type) {
  switch (type) {
    case 5120:
    case 5121: return 1;
    case 5122:
    case 5123: return 2;
    case 5125:
    case 5126: return 4;
    default: return 0;
  }
}

// Element shape of an accessor type: rows x columns (vectors have one column).
bool type_shape(const std::string& type, int& rows, int& cols) {
  cols = 1;
  if (type == "SCALAR") rows = 1;
  else if (type == "VEC2") rows = 2;
  else if (type == "VEC3") rows = 3;
  else if (type == "VEC4") rows = 4;
  else if (type == "MAT2") rows = cols = 2;
  else if (type == "MAT3") rows = cols = 3;
  else if (type == "MAT4") rows = cols = 4;
  else return false;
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
    case 5120: return load<std::int8_t>(p);
    case 5121: return load<std::uint8_t>(p);
    case 5122: return load<std::int16_t>(p);
    case 5123: return load<std::uint16_t>(p);
    case 5125: return load<std::uint32_t>(p);
    default: return load<float>(p);
  }
}

// glTF 2.0 section 3.11: signed values map with max(c / MAX, -1).
double normalize(double c, int type) {
  switch (type) {
    case 5120: return std::max(c / 127.0, -1.0);
    case 5121: return c / 255.0;
    case 5122: return std::max(c / 32767.0, -1.0);
    case 5123: return c / 65535.0;
    case 5125: return c / 4294967295.0;
    default: return c;
  }
}

}  // namespace

AccessorReader::AccessorReader(const Context& ctx, const json& doc, const std::vector<std::vector<std::uint8_t>>& buffers)
    : ctx_(ctx), doc_(doc), buffers_(buffers) {
  accessors_ = &array_member(ctx, doc, "accessors", "document");
  buffer_views_ = &array_member(ctx, doc, "bufferViews", "document");
  cache_.resize(accessors_->size());
}

std::shared_ptr<const AccessorValues> AccessorReader::read(int index, const std::string& usage, bool force_normalized) {
  if (index < 0 || static_cast<std::size_t>(index) >= accessors_->size())
    ctx_.fail("accessor " + std::to_string(index) + " (" + usage + ") does not exist: the file has " +
              std::to_string(accessors_->size()) + " accessors");
  if (!force_normalized && cache_[index]) return cache_[index];
  auto values = std::make_shared<const AccessorValues>(decode(index, usage, force_normalized));
  if (!force_normalized) cache_[index] = values;
  return values;
}

AccessorValues AccessorReader::decode(int index, const std::string& usage, bool force_normalized) const {
  const json& acc = (*accessors_)[index];
  const std::string where = "accessor " + std::to_string(index) + " (" + usage + ")";
  auto fail = [&](const std::string& what) { ctx_.fail(where + ": " + what); };
  if (!acc.is_object()) fail("is not an object");

  AccessorValues out;
  out.component_type = static_cast<int>(int_member(ctx_, acc, "componentType", 0, where));
  const int csize = component_size(out.component_type);
  if (csize == 0) fail("componentType " + std::to_string(out.component_type) + " is not a glTF component type");
  int rows = 0, cols = 0;
  const std::string type = string_member(ctx_, acc, "type", "", where);
  if (!type_shape(type, rows, cols)) fail("type '" + type + "' is not a glTF accessor type");
  out.width = rows * cols;
  const bool is_int = out.component_type != 5126;
  out.normalized = is_int && (bool_member(ctx_, acc, "normalized", false, where) || force_normalized);
  const std::int64_t count = int_member(ctx_, acc, "count", -1, where);
  if (count < 0) fail("count is missing or negative");
  // Matrix columns start on 4-byte boundaries (glTF 2.0 section 3.6.2.4).
  const std::size_t col_bytes = static_cast<std::size_t>(rows * csize);
  const std::size_t col_stride = cols > 1 ? (col_bytes + 3) / 4 * 4 : col_bytes;
  const std::size_t elem_size = col_stride * static_cast<std::size_t>(cols);
  out.count = static_cast<std::size_t>(count);

  // Bytes [offset, offset + length) of bufferView bv, checked against its buffer.
  auto view_bytes = [&](int bv, const std::string& what, std::size_t& length, std::size_t& stride) -> const std::uint8_t* {
    const json& view = (*buffer_views_)[bv];
    const std::string vwhere = "bufferView " + std::to_string(bv);
    const int b = index_member(ctx_, view, "buffer", buffers_.size(), "buffers", vwhere, -1);
    if (b < 0) ctx_.fail(vwhere + ": buffer is missing");
    const std::int64_t off = int_member(ctx_, view, "byteOffset", 0, vwhere);
    const std::int64_t len = int_member(ctx_, view, "byteLength", -1, vwhere);
    const std::int64_t str = int_member(ctx_, view, "byteStride", 0, vwhere);
    const std::size_t have = buffers_[b].size();
    if (off < 0 || len < 0 || static_cast<std::uint64_t>(off) > have || static_cast<std::uint64_t>(len) > have - static_cast<std::size_t>(off))
      fail(what + " bufferView " + std::to_string(bv) + " (bytes " + std::to_string(off) + ".." +
           std::to_string(off + len) + ") lies outside buffer " + std::to_string(b) + " (" + std::to_string(have) + " bytes)");
    if (str != 0 && (str < 4 || str > 252))
      fail("bufferView " + std::to_string(bv) + " byteStride " + std::to_string(str) + " is outside 4..252");
    length = static_cast<std::size_t>(len);
    stride = static_cast<std::size_t>(str);
    return buffers_[b].data() + off;
  };

  // Range check of `n` elements of `size` bytes at `offset` with `stride` inside `length`.
  auto check_range = [&](const std::string& what, std::size_t offset, std::size_t n, std::size_t stride,
                         std::size_t size, std::size_t length) {
    if (n == 0) return;
    // No overflow: count is capped at 2^32 below and stride at 252.
    const std::uint64_t end = std::uint64_t{offset} + (std::uint64_t{n} - 1) * stride + size;
    if (end > length)
      fail(what + " needs bytes " + std::to_string(offset) + ".." + std::to_string(end) + " (" + std::to_string(n) +
           " elements of " + std::to_string(size) + " bytes, stride " + std::to_string(stride) + ") but its bufferView has " +
           std::to_string(length) + " bytes");
  };

  auto decode_elements = [&](const std::uint8_t* base, std::size_t n, std::size_t stride, double* dst) {
    if (out.component_type == 5126 && cols == 1 && !out.normalized) {
      for (std::size_t e = 0; e < n; ++e) {
        float f[4];
        std::memcpy(f, base + e * stride, sizeof(float) * rows);
        for (int r = 0; r < rows; ++r) dst[e * out.width + r] = f[r];
      }
      return;
    }
    for (std::size_t e = 0; e < n; ++e)
      for (int c = 0; c < cols; ++c)
        for (int r = 0; r < rows; ++r) {
          const double v = load_component(base + e * stride + c * col_stride + r * csize, out.component_type);
          dst[e * out.width + c * rows + r] = out.normalized ? normalize(v, out.component_type) : v;
        }
  };

  const int bv = index_member(ctx_, acc, "bufferView", buffer_views_->size(), "bufferViews", where, -1);
  const std::int64_t acc_offset = int_member(ctx_, acc, "byteOffset", 0, where);
  if (acc_offset < 0) fail("byteOffset is negative");
  if (bv < 0 && acc_offset != 0) fail("byteOffset without a bufferView");
  if (out.count > (std::size_t{1} << 32)) fail("count " + std::to_string(out.count) + " is implausibly large");
  // Without a bufferView nothing bounds the count by the file's size; a sparse morph target
  // of 16 M vertices is already far beyond any rig.
  if (bv < 0 && out.count > (std::size_t{1} << 24))
    fail("count " + std::to_string(out.count) + " without a bufferView is implausibly large");
  if (bv >= 0) {
    std::size_t length = 0, stride = 0;
    const std::uint8_t* base = view_bytes(bv, "its", length, stride);
    if (stride == 0) stride = elem_size;
    if (stride < elem_size)
      fail("bufferView " + std::to_string(bv) + " byteStride " + std::to_string(stride) + " is smaller than one element (" +
           std::to_string(elem_size) + " bytes)");
    // Checked before allocating: the count is now bounded by real bytes.
    check_range("reading it", static_cast<std::size_t>(acc_offset), out.count, stride, elem_size, length);
    out.values.resize(out.count * out.width);
    if (out.count > 0) decode_elements(base + acc_offset, out.count, stride, out.values.data());
  } else {
    out.values.assign(out.count * out.width, 0.0);  // zeros (sparse may fill in)
  }

  if (const json* sparse = find(acc, "sparse")) {
    const std::string swhere = where + ".sparse";
    const std::int64_t scount = int_member(ctx_, *sparse, "count", -1, swhere);
    if (scount < 1 || static_cast<std::size_t>(scount) > out.count)
      fail("sparse.count " + std::to_string(scount) + " must be between 1 and the accessor count " + std::to_string(out.count));
    const std::size_t n = static_cast<std::size_t>(scount);
    const json* idx = find(*sparse, "indices");
    const json* val = find(*sparse, "values");
    if (!idx || !val) fail("sparse needs both indices and values");
    const int ibv = index_member(ctx_, *idx, "bufferView", buffer_views_->size(), "bufferViews", swhere + ".indices", -1);
    const int vbv = index_member(ctx_, *val, "bufferView", buffer_views_->size(), "bufferViews", swhere + ".values", -1);
    if (ibv < 0 || vbv < 0) fail("sparse indices and values need a bufferView each");
    const int itype = static_cast<int>(int_member(ctx_, *idx, "componentType", 0, swhere + ".indices"));
    if (itype != 5121 && itype != 5123 && itype != 5125)
      fail("sparse.indices.componentType " + std::to_string(itype) + " is not an unsigned integer type");
    const std::int64_t ioff = int_member(ctx_, *idx, "byteOffset", 0, swhere + ".indices");
    const std::int64_t voff = int_member(ctx_, *val, "byteOffset", 0, swhere + ".values");
    if (ioff < 0 || voff < 0) fail("sparse byteOffset is negative");
    std::size_t ilen = 0, istride = 0, vlen = 0, vstride = 0;
    const std::uint8_t* ibase = view_bytes(ibv, "sparse indices", ilen, istride);
    const std::uint8_t* vbase = view_bytes(vbv, "sparse values", vlen, vstride);
    const std::size_t isize = static_cast<std::size_t>(component_size(itype));
    check_range("sparse indices", static_cast<std::size_t>(ioff), n, isize, isize, ilen);
    check_range("sparse values", static_cast<std::size_t>(voff), n, elem_size, elem_size, vlen);
    std::vector<double> subst(n * out.width);
    decode_elements(vbase + voff, n, elem_size, subst.data());
    for (std::size_t k = 0; k < n; ++k) {
      const double di = load_component(ibase + ioff + k * isize, itype);
      const std::size_t i = static_cast<std::size_t>(di);
      if (i >= out.count)
        fail("sparse index " + std::to_string(i) + " (entry " + std::to_string(k) + ") is not below count " +
             std::to_string(out.count));
      std::copy(subst.begin() + k * out.width, subst.begin() + (k + 1) * out.width, out.values.begin() + i * out.width);
    }
  }
  return out;
}

}  // namespace a3syn::gltf
