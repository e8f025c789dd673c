#pragma once
// JSON text to a value, with read_json_file's error style: parse errors and numbers beyond
// double range are InvalidInput naming the file, never the parser's own exception.
#include <string>

#include <nlohmann/json_fwd.hpp>

namespace a3syn {

//! Parses the text of a file called name; InvalidInput "<name>: invalid JSON: ...".
nlohmann::json parse_json_text(const std::string& text, const std::string& name);

}  // namespace a3syn
