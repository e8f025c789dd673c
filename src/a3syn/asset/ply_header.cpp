#include "a3syn/asset/ply_header.h"

#include <algorithm>
#include <map>
#include <sstream>
#include <vector>

#include "a3syn/core/errors.h"
#include "a3syn/core/format.h"

namespace a3syn {
namespace {

// Bytes of a binary value of each PLY type name.
int type_size(const std::string& t) {
  static const std::map<std::string, int> sizes = {
      {"char", 1},  {"uchar", 1},   {"int8", 1},   {"uint8", 1},  {"short", 2}, {"ushort", 2},
      {"int16", 2}, {"uint16", 2},  {"int", 4},    {"uint", 4},   {"int32", 4}, {"uint32", 4},
      {"float", 4}, {"float32", 4}, {"double", 8}, {"float64", 8}};
  const auto it = sizes.find(t);
  return it == sizes.end() ? 0 : it->second;
}

struct Element {
  std::uint64_t count = 0;
  std::uint64_t values = 0;     //!< properties per element (a list counts as its length field)
  std::uint64_t min_bytes = 0;  //!< binary bytes per element at least (lists of length 0)
};

}  // namespace

void check_ply_header(const std::uint8_t* data, std::size_t size, const std::string& name) {
  const auto bad = [&](const std::string& what) {
    return InvalidInput(name + ": PLY header: " + what);
  };
  // The header is text and short; 1 MiB without end_header is not a PLY file.
  const std::string head(reinterpret_cast<const char*>(data), std::min<std::size_t>(size, 1 << 20));
  std::istringstream in(head);
  std::string line;
  std::size_t consumed = 0;
  std::vector<Element> elements;
  std::string ply_format;
  bool ended = false;
  for (int n = 0; std::getline(in, line); ++n) {
    consumed += line.size() + (in.eof() ? 0 : 1);
    if (!line.empty() && line.back() == '\r') line.pop_back();
    // assimp splits header lines on its own terms: a vertical tab inside a line (fuzz_assimp)
    // made its reader and ours see different properties, and its triangulation abort.
    for (char c : line)
      if (static_cast<unsigned char>(c) < 0x20 && c != '\t')
        throw bad("a control character in line " + std::to_string(n + 1));
    std::istringstream words(line);
    std::string word;
    words >> word;
    if (n == 0) {
      if (line != "ply") throw bad("the file does not start with 'ply'");
      continue;
    }
    if (word == "end_header") {
      ended = true;
      break;
    }
    if (word == "comment" || word == "obj_info" || word.empty()) continue;
    if (word == "format") {
      words >> ply_format;
      if (ply_format != "ascii" && ply_format != "binary_little_endian" &&
          ply_format != "binary_big_endian")
        throw bad("unknown format '" + ply_format + "'");
    } else if (word == "element") {
      std::string element_name, count;
      words >> element_name >> count;
      if (count.empty() || count.size() > 10 ||
          count.find_first_not_of("0123456789") != std::string::npos)
        throw bad(format("element '%s' has no count (a whole number): '%s'", element_name.c_str(),
                         count.c_str()));
      elements.push_back({std::stoull(count), 0, 0});
    } else if (word == "property") {
      if (elements.empty()) throw bad("a property before any element");
      std::string type;
      words >> type;
      if (type == "list") {
        std::string count_type, item_type;
        words >> count_type >> item_type;
        if (!type_size(count_type) || !type_size(item_type))
          throw bad(format("unknown list types '%s %s'", count_type.c_str(), item_type.c_str()));
        type = count_type;
      } else if (!type_size(type)) {
        throw bad("unknown property type '" + type + "'");
      }
      elements.back().values += 1;
      elements.back().min_bytes += static_cast<std::uint64_t>(type_size(type));
    } else {
      throw bad("unknown line '" + line.substr(0, 40) + "'");
    }
  }
  if (!ended) throw bad("no end_header");
  if (ply_format.empty()) throw bad("no format line");
  const std::uint64_t body = size - std::min(size, consumed);
  const bool ascii = ply_format == "ascii";
  // 64-bit: counts below 10^10 times at most a few hundred bytes cannot overflow.
  std::uint64_t need = 0;
  for (const Element& e : elements) need += e.count * (ascii ? e.values : e.min_bytes);
  if (need > body)
    throw bad("its elements need at least " + std::to_string(need) + " bytes, the file has " +
              std::to_string(body) + " after the header");
}

}  // namespace a3syn
