#include "a3syn/backends/verdict_parse.h"

#include <algorithm>
#include <cctype>
#include <nlohmann/json.hpp>
#include <optional>
#include <regex>

namespace a3syn {

namespace {

std::string lower(std::string s) {
  std::transform(s.begin(), s.end(), s.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return s;
}

std::string trim(const std::string& s) {
  const auto b = s.find_first_not_of(" \t\r\n\"'`.*");
  if (b == std::string::npos) return "";
  const auto e = s.find_last_not_of(" \t\r\n\"'`.*");
  return s.substr(b, e - b + 1);
}

std::optional<bool> word_value(const std::string& word) {
  const std::string w = lower(trim(word));
  if (w == "true" || w == "yes" || w == "y" || w == "valid" || w == "1") return true;
  if (w == "false" || w == "no" || w == "n" || w == "invalid" || w == "0") return false;
  return std::nullopt;
}

std::optional<bool> json_value(const nlohmann::json& v) {
  if (v.is_boolean()) return v.get<bool>();
  if (v.is_number_integer()) {
    if (v.get<long long>() == 1) return true;
    if (v.get<long long>() == 0) return false;
  }
  if (v.is_string()) return word_value(v.get<std::string>());
  return std::nullopt;
}

std::string shorten(const std::string& s) {
  std::string t = trim(s).substr(0, 300);
  std::replace(t.begin(), t.end(), '\n', ' ');
  return t;
}

//! Every balanced {...} of the text, outermost first, in order.
std::vector<std::string> brace_blocks(const std::string& text) {
  std::vector<std::string> blocks;
  for (std::size_t start = text.find('{'); start != std::string::npos;) {
    int depth = 0;
    bool in_string = false;
    std::size_t end = std::string::npos;
    for (std::size_t i = start; i < text.size(); ++i) {
      const char c = text[i];
      if (in_string) {
        if (c == '\\')
          ++i;
        else if (c == '"')
          in_string = false;
      } else if (c == '"') {
        in_string = true;
      } else if (c == '{') {
        ++depth;
      } else if (c == '}' && --depth == 0) {
        end = i;
        break;
      }
    }
    if (end == std::string::npos) break;
    blocks.push_back(text.substr(start, end - start + 1));
    start = text.find('{', end + 1);
  }
  return blocks;
}

std::optional<Verdict> from_json(const std::string& block) {
  nlohmann::json j;
  try {
    j = nlohmann::json::parse(block);
  } catch (const nlohmann::json::parse_error&) {
    return std::nullopt;
  }
  if (!j.is_object()) return std::nullopt;
  for (const char* key : {"is_valid", "isValid", "valid"}) {
    if (!j.contains(key)) continue;
    const std::optional<bool> v = json_value(j[key]);
    if (!v) return std::nullopt;
    Verdict verdict{*v, ""};
    if (j.contains("reason") && j["reason"].is_string())
      verdict.reason = j["reason"].get<std::string>();
    return verdict;
  }
  return std::nullopt;
}

}  // namespace

Verdict parse_verdict(const std::string& answer) {
  for (const std::string& block : brace_blocks(answer))
    if (std::optional<Verdict> v = from_json(block)) {
      if (v->reason.empty()) v->reason = shorten(answer);
      return *v;
    }
  // Python-style or otherwise broken JSON: 'is_valid': True, is_valid = yes, ...
  static const std::regex key_value(
      R"re(["']?(?:is_valid|isvalid|valid)["']?\s*[:=]\s*["']?(true|false|yes|no|1|0)\b)re",
      std::regex::icase);
  std::smatch m;
  if (std::regex_search(answer, m, key_value)) return {*word_value(m[1]), shorten(answer)};
  // A bare answer: "Yes.", "no", "True" as the first word.
  static const std::regex first_word(R"(^[\s"'`*]*([A-Za-z01]+))");
  if (std::regex_search(answer, m, first_word))
    if (const std::optional<bool> v = word_value(m[1])) return {*v, shorten(answer)};
  return {false, "unreadable verifier answer (expected {\"is_valid\": true|false}): " +
                     (shorten(answer).empty() ? std::string("empty answer") : shorten(answer))};
}

}  // namespace a3syn
