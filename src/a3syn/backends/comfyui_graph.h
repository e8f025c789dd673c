#pragma once
// ComfyUI API-format graphs with placeholders (docs/backends.md): the built-in Flux templates
// for stage 1 (ControlNet inpainting) and stage 2 (partial denoising), a user's own file, and
// the substitution of a request's values.
#include <cstdint>
#include <filesystem>
#include <string>

#include <nlohmann/json.hpp>

namespace a3syn {

struct GraphTemplate {
  nlohmann::json graph;  //!< node id -> {class_type, inputs}
  std::string source;    //!< "built-in:<name>" or the file path
  std::string digest;    //!< SHA-256 of the template text, so a changed file changes cache keys
};

//! The values a placeholder can stand for.
struct GraphValues {
  std::string image;  //!< uploaded image name (LoadImage)
  std::string mask;   //!< uploaded mask name (LoadImageMask, channel red, white = repaint)
  std::string prompt;
  std::uint64_t seed = 0;
  double denoise = 1.0;
  int width = 0;
  int height = 0;
};

//! Text of the compiled-in template of stage 1 or 2 (graphs/*.json).
const char* builtin_graph_text(int stage);

//! The built-in template of stage 1 or 2.
GraphTemplate builtin_graph(int stage);

//! A user's API-format graph. InvalidInput naming the file for a file that is not an
//! API-format graph (including ComfyUI's UI "workflow" format), an unknown placeholder, or
//! no {{image}} placeholder.
GraphTemplate read_graph_template(const std::filesystem::path& file);

//! Parses and checks template text; `source` names it in errors.
GraphTemplate parse_graph_template(const std::string& text, const std::string& source);

//! The graph with every placeholder replaced: a string that is exactly "{{seed}}" becomes the
//! number (typed), a placeholder inside a longer string is replaced as text.
nlohmann::json fill_graph(const GraphTemplate& graph, const GraphValues& values);

}  // namespace a3syn
