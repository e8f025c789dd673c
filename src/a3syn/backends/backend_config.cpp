#include "a3syn/backends/backend_config.h"

#include <functional>
#include <map>
#include <nlohmann/json.hpp>

#include "a3syn/core/errors.h"
#include "a3syn/core/file_io.h"
#include "a3syn/core/format.h"

namespace a3syn {

namespace {

using nlohmann::json;

struct Reader {
  const std::filesystem::path& file;
  const std::filesystem::path dir;

  [[noreturn]] void fail(const std::string& key, const std::string& what) const {
    throw InvalidInput(file.string() + ": key '" + key + "': " + what);
  }
  std::string text(const json& v, const std::string& key) const {
    if (!v.is_string()) fail(key, "expected a string");
    return v.get<std::string>();
  }
  std::filesystem::path path(const json& v, const std::string& key) const {
    const std::filesystem::path p = text(v, key);
    return p.empty() || p.is_absolute() ? p : dir / p;
  }
  double number(const json& v, const std::string& key, double lo) const {
    if (!v.is_number()) fail(key, "expected a number");
    const double x = v.get<double>();
    if (!(x >= lo)) fail(key, "must be at least " + std::to_string(lo));
    return x;
  }
  int integer(const json& v, const std::string& key, int lo) const {
    if (!v.is_number_integer()) fail(key, "expected an integer");
    const auto x = v.get<long long>();
    if (x < lo || x > 1000000) fail(key, "out of range");
    return static_cast<int>(x);
  }
};

using Setter = std::function<void(const Reader&, const json&, const std::string&, BackendConfig&)>;

//! Each object of the file and its keys; unknown keys are errors so typos do not go unnoticed.
const std::map<std::string, std::map<std::string, Setter>>& sections() {
  static const std::map<std::string, std::map<std::string, Setter>> s = {
      {"comfyui",
       {{"url", [](auto& r, auto& v, auto& k, auto& c) { c.comfyui_url = r.text(v, k); }},
        {"graph_stage1",
         [](auto& r, auto& v, auto& k, auto& c) { c.comfyui_graph_stage1 = r.path(v, k); }},
        {"graph_stage2",
         [](auto& r, auto& v, auto& k, auto& c) { c.comfyui_graph_stage2 = r.path(v, k); }}}},
      {"sdapi",
       {{"url", [](auto& r, auto& v, auto& k, auto& c) { c.sdapi_url = r.text(v, k); }},
        {"steps", [](auto& r, auto& v, auto& k, auto& c) { c.sdapi_steps = r.integer(v, k, 1); }},
        {"cfg_scale",
         [](auto& r, auto& v, auto& k, auto& c) { c.sdapi_cfg_scale = r.number(v, k, 0); }},
        {"model", [](auto& r, auto& v, auto& k, auto& c) { c.sdapi_model = r.text(v, k); }}}},
      {"verifier",
       {{"url", [](auto& r, auto& v, auto& k, auto& c) { c.verifier_url = r.text(v, k); }},
        {"model", [](auto& r, auto& v, auto& k, auto& c) { c.verifier_model = r.text(v, k); }},
        {"key_env",
         [](auto& r, auto& v, auto& k, auto& c) { c.verifier_key_env = r.text(v, k); }}}},
      {"features",
       {{"model", [](auto& r, auto& v, auto& k, auto& c) { c.feature_model = r.path(v, k); }},
        {"image_size",
         [](auto& r, auto& v, auto& k, auto& c) { c.feature_image_size = r.integer(v, k, 1); }},
        {"patch", [](auto& r, auto& v, auto& k, auto& c) { c.feature_patch = r.integer(v, k, 1); }},
        {"upsample",
         [](auto& r, auto& v, auto& k, auto& c) { c.feature_upsample = r.integer(v, k, 1); }}}},
      {"clip",
       {{"model", [](auto& r, auto& v, auto& k, auto& c) { c.clip_model = r.path(v, k); }},
        {"vocab", [](auto& r, auto& v, auto& k, auto& c) { c.clip_vocab = r.path(v, k); }}}},
  };
  return s;
}

const std::map<std::string, Setter>& top_level() {
  static const std::map<std::string, Setter> s = {
      {"timeout_s",
       [](auto& r, auto& v, auto& k, auto& c) { c.timeout_s = r.number(v, k, 0.001); }},
      {"connect_timeout_s",
       [](auto& r, auto& v, auto& k, auto& c) { c.connect_timeout_s = r.number(v, k, 0.001); }},
      {"retries", [](auto& r, auto& v, auto& k, auto& c) { c.retries = r.integer(v, k, 0); }},
      {"retry_delay_s",
       [](auto& r, auto& v, auto& k, auto& c) { c.retry_delay_s = r.number(v, k, 0); }},
      {"cache", [](auto& r, auto& v, auto& k, auto& c) { c.cache_dir = r.path(v, k); }},
      {"torch_device", [](auto& r, auto& v, auto& k, auto& c) { c.torch_device = r.text(v, k); }},
  };
  return s;
}

}  // namespace

BackendConfig read_backend_config(const std::filesystem::path& file, BackendConfig base) {
  const json j = read_json_file(file);
  const Reader reader{file, file.parent_path()};
  if (!j.is_object()) throw InvalidInput(file.string() + ": expected a JSON object at the top");
  for (const auto& [key, value] : j.items()) {
    if (const auto it = top_level().find(key); it != top_level().end()) {
      it->second(reader, value, key, base);
      continue;
    }
    const auto section = sections().find(key);
    if (section == sections().end()) reader.fail(key, "unknown key (see docs/backends.md)");
    if (!value.is_object()) reader.fail(key, "expected an object");
    for (const auto& [sub, v] : value.items()) {
      const std::string name = format("%s.%s", key.c_str(), sub.c_str());
      const auto it = section->second.find(sub);
      if (it == section->second.end()) reader.fail(name, "unknown key (see docs/backends.md)");
      it->second(reader, v, name, base);
    }
  }
  return base;
}

}  // namespace a3syn
