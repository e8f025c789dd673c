#include "a3syn/asset/gltf_json.h"

#include <cmath>

#include "a3syn/core/errors.h"

namespace a3syn::gltf {

void Context::fail(const std::string& what) const { throw InvalidInput(file + ": " + what); }

void Context::warn(const std::string& what) const {
  if (warnings) warnings->push_back(what);
}

const json* find(const json& obj, const char* key) {
  if (!obj.is_object()) return nullptr;
  auto it = obj.find(key);
  return it == obj.end() ? nullptr : &*it;
}

const json& array_member(const Context& ctx, const json& obj, const char* key,
                         const std::string& where) {
  static const json empty = json::array();
  const json* v = find(obj, key);
  if (!v) return empty;
  if (!v->is_array()) ctx.fail(where + "." + key + " is not an array");
  return *v;
}

std::int64_t int_member(const Context& ctx, const json& obj, const char* key, std::int64_t dflt,
                        const std::string& where) {
  const json* v = find(obj, key);
  if (!v) return dflt;
  // Integers beyond int64 (stored unsigned by the parser) and floats beyond 2^53 are not
  // indices or counts of any real file; converting them would be undefined behaviour.
  constexpr double kLimit = 9007199254740992.0;  // 2^53
  if (v->is_number_unsigned()) {
    if (v->get<std::uint64_t>() <= static_cast<std::uint64_t>(kLimit))
      return static_cast<std::int64_t>(v->get<std::uint64_t>());
  } else if (v->is_number_integer()) {
    const std::int64_t i = v->get<std::int64_t>();
    if (i >= -static_cast<std::int64_t>(kLimit) && i <= static_cast<std::int64_t>(kLimit)) return i;
  } else if (v->is_number_float()) {
    // Some exporters write integral values as 3.0.
    const double d = v->get<double>();
    if (std::abs(d) <= kLimit && d == std::floor(d)) return static_cast<std::int64_t>(d);
  }
  ctx.fail(where + "." + key + " is not an integer of at most 2^53 (" + v->dump() + ")");
}

int index_member(const Context& ctx, const json& obj, const char* key, std::size_t size,
                 const char* kind, const std::string& where, int dflt) {
  const json* v = find(obj, key);
  if (!v) return dflt;
  const std::int64_t i = int_member(ctx, obj, key, dflt, where);
  if (i < 0 || static_cast<std::uint64_t>(i) >= size)
    ctx.fail(where + "." + key + " = " + std::to_string(i) + " but the file has " +
             std::to_string(size) + " " + kind);
  return static_cast<int>(i);
}

double number_member(const Context& ctx, const json& obj, const char* key, double dflt,
                     const std::string& where) {
  const json* v = find(obj, key);
  if (!v) return dflt;
  if (!v->is_number()) ctx.fail(where + "." + key + " is not a number (" + v->dump() + ")");
  return v->get<double>();
}

bool bool_member(const Context& ctx, const json& obj, const char* key, bool dflt,
                 const std::string& where) {
  const json* v = find(obj, key);
  if (!v) return dflt;
  if (!v->is_boolean()) ctx.fail(where + "." + key + " is not a boolean (" + v->dump() + ")");
  return v->get<bool>();
}

std::string string_member(const Context& ctx, const json& obj, const char* key,
                          const std::string& dflt, const std::string& where) {
  const json* v = find(obj, key);
  if (!v) return dflt;
  if (!v->is_string()) ctx.fail(where + "." + key + " is not a string (" + v->dump() + ")");
  return v->get<std::string>();
}

std::vector<double> number_array(const Context& ctx, const json& obj, const char* key,
                                 std::size_t n, const std::string& where) {
  const json* v = find(obj, key);
  if (!v) return {};
  if (!v->is_array() || v->size() != n)
    ctx.fail(where + "." + key + " must be an array of " + std::to_string(n) + " numbers");
  std::vector<double> out;
  out.reserve(n);
  for (const json& x : *v) {
    if (!x.is_number())
      ctx.fail(where + "." + key + " must be an array of " + std::to_string(n) + " numbers");
    out.push_back(x.get<double>());
  }
  return out;
}

}  // namespace a3syn::gltf
