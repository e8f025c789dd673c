#pragma once
// Checked access to glTF JSON members for the reader: every failure is an InvalidInput that
// names the file, where in the document it happened and what is wrong.
#include <cstdint>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

namespace a3syn::gltf {

using json = nlohmann::json;

//! The file being read (for messages) and where non-fatal findings go.
struct Context {
  std::string file;
  std::vector<std::string>* warnings = nullptr;

  [[noreturn]] void fail(const std::string& what) const;
  void warn(const std::string& what) const;
};

//! Member of an object, or nullptr when absent (or obj is not an object).
const json* find(const json& obj, const char* key);

//! Array member; an empty array when absent; fails when present but not an array.
const json& array_member(const Context& ctx, const json& obj, const char* key, const std::string& where);

//! Integer member (dflt when absent); fails when present but not an integer.
std::int64_t int_member(const Context& ctx, const json& obj, const char* key, std::int64_t dflt,
                        const std::string& where);

//! Index into an array of `size` items (dflt when absent); fails when out of range.
//! kind names the array in the message ("accessors").
int index_member(const Context& ctx, const json& obj, const char* key, std::size_t size, const char* kind,
                 const std::string& where, int dflt = -1);

double number_member(const Context& ctx, const json& obj, const char* key, double dflt, const std::string& where);
bool bool_member(const Context& ctx, const json& obj, const char* key, bool dflt, const std::string& where);
std::string string_member(const Context& ctx, const json& obj, const char* key, const std::string& dflt,
                          const std::string& where);

//! Array of numbers of exactly n entries (fails otherwise); empty vector when absent.
std::vector<double> number_array(const Context& ctx, const json& obj, const char* key, std::size_t n,
                                 const std::string& where);

}  // namespace a3syn::gltf
