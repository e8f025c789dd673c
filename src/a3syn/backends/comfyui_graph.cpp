#include "a3syn/backends/comfyui_graph.h"

#include <array>
#include <functional>
#include <sstream>

#include "a3syn/backends/content_hash.h"
#include "a3syn/core/errors.h"
#include "a3syn/core/file_io.h"
#include "a3syn/core/format.h"

namespace a3syn {

namespace {

using nlohmann::json;

constexpr std::array<const char*, 7> kPlaceholders = {"image",   "mask",  "prompt", "seed",
                                                      "denoise", "width", "height"};

json typed_value(const std::string& name, const GraphValues& v) {
  if (name == "image") return v.image;
  if (name == "mask") return v.mask;
  if (name == "prompt") return v.prompt;
  if (name == "seed") return v.seed;
  if (name == "denoise") return v.denoise;
  if (name == "width") return v.width;
  return v.height;
}

std::string text_value(const std::string& name, const GraphValues& v) {
  const json j = typed_value(name, v);
  return j.is_string() ? j.get<std::string>() : j.dump();
}

//! Calls visit(name, start, length) for every {{name}} in s.
void each_placeholder(
    const std::string& s,
    const std::function<void(const std::string&, std::size_t, std::size_t)>& visit) {
  for (std::size_t at = s.find("{{"); at != std::string::npos; at = s.find("{{", at + 2)) {
    const std::size_t end = s.find("}}", at + 2);
    if (end == std::string::npos) return;
    visit(s.substr(at + 2, end - at - 2), at, end + 2 - at);
  }
}

bool known(const std::string& name) {
  for (const char* p : kPlaceholders)
    if (name == p) return true;
  return false;
}

json fill(const json& node, const GraphValues& values) {
  if (node.is_object()) {
    json out = json::object();
    for (const auto& [k, v] : node.items()) out[k] = fill(v, values);
    return out;
  }
  if (node.is_array()) {
    json out = json::array();
    for (const json& v : node) out.push_back(fill(v, values));
    return out;
  }
  if (!node.is_string()) return node;
  const std::string s = node.get<std::string>();
  if (s.size() > 4 && s.rfind("{{", 0) == 0 && s.find("{{", 2) == std::string::npos &&
      s.substr(s.size() - 2) == "}}" && known(s.substr(2, s.size() - 4)))
    return typed_value(s.substr(2, s.size() - 4), values);
  std::string out;
  std::size_t copied = 0;
  each_placeholder(s, [&](const std::string& name, std::size_t at, std::size_t length) {
    if (!known(name)) return;
    out += s.substr(copied, at - copied) + text_value(name, values);
    copied = at + length;
  });
  return out + s.substr(copied);
}

}  // namespace

GraphTemplate parse_graph_template(const std::string& text, const std::string& source) {
  GraphTemplate t;
  t.source = source;
  t.digest = sha256_hex(text);
  try {
    t.graph = json::parse(text);
  } catch (const json::parse_error& e) {
    throw InvalidInput(source + ": invalid JSON: " + e.what());
  }
  if (!t.graph.is_object() || t.graph.empty())
    throw InvalidInput(source + ": expected an API-format graph {node id: {class_type, inputs}}");
  if (t.graph.contains("nodes") && t.graph["nodes"].is_array())
    throw InvalidInput(source +
                       ": this is ComfyUI's UI workflow format; export the graph with "
                       "'Save (API Format)' instead");
  bool has_image = false;
  for (const auto& [id, node] : t.graph.items()) {
    if (!node.is_object() || !node.contains("class_type") || !node["class_type"].is_string() ||
        !node.contains("inputs") || !node["inputs"].is_object())
      throw InvalidInput(format("%s: node '%s' is not {\"class_type\": ..., \"inputs\": {...}}",
                                source.c_str(), id.c_str()));
    for (const auto& [input, value] : node["inputs"].items()) {
      if (!value.is_string()) continue;
      // Named copies: clang 14 (CI's sanitizer build) cannot capture structured bindings.
      const std::string& node_id = id;
      const std::string& input_name = input;
      each_placeholder(
          value.get<std::string>(), [&](const std::string& name, std::size_t, std::size_t) {
            if (!known(name))
              throw InvalidInput(
                  format("%s: node '%s' input '%s': unknown placeholder {{%s}} "
                         "(known: image, mask, prompt, seed, denoise, width, height)",
                         source.c_str(), node_id.c_str(), input_name.c_str(), name.c_str()));
            has_image = has_image || name == "image";
          });
    }
  }
  if (!has_image)
    throw InvalidInput(
        source + ": no {{image}} placeholder; a LoadImage node needs \"image\": \"{{image}}\"");
  return t;
}

GraphTemplate builtin_graph(int stage) {
  return parse_graph_template(builtin_graph_text(stage), stage == 1
                                                             ? "built-in:flux-controlnet-inpaint"
                                                             : "built-in:flux-partial-denoise");
}

GraphTemplate read_graph_template(const std::filesystem::path& file) {
  return parse_graph_template(read_file_text(file), file.string());
}

json fill_graph(const GraphTemplate& graph, const GraphValues& values) {
  return fill(graph.graph, values);
}

}  // namespace a3syn
