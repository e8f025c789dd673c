#include "a3syn/backends/clip_tokenizer.h"

#include <zlib.h>

#include <algorithm>
#include <charconv>
#include <climits>
#include <cstdio>
#include <fstream>
#include <iterator>

#include "a3syn/core/errors.h"
#include "a3syn/core/file_io.h"

namespace a3syn {
namespace {

// CLIP keeps the merges of lines 1 .. 48,894 of its file (49,152 ids minus the 256 bytes,
// their 256 end-of-word forms ... as CLIP's SimpleTokenizer slices it: 49152 - 256 - 2).
constexpr int kMerges = 49152 - 256 - 2;

std::string utf8(char32_t c) {
  std::string s;
  if (c < 0x80) {
    s += static_cast<char>(c);
  } else if (c < 0x800) {
    s += static_cast<char>(0xC0 | (c >> 6));
    s += static_cast<char>(0x80 | (c & 0x3F));
  } else if (c < 0x10000) {
    s += static_cast<char>(0xE0 | (c >> 12));
    s += static_cast<char>(0x80 | ((c >> 6) & 0x3F));
    s += static_cast<char>(0x80 | (c & 0x3F));
  } else {
    s += static_cast<char>(0xF0 | (c >> 18));
    s += static_cast<char>(0x80 | ((c >> 12) & 0x3F));
    s += static_cast<char>(0x80 | ((c >> 6) & 0x3F));
    s += static_cast<char>(0x80 | (c & 0x3F));
  }
  return s;
}

//! One code point and the bytes it came from; an invalid byte stands for itself (U+FFFD's
//! place) so that no input byte is lost.
struct CodePoint {
  char32_t c = 0;
  std::size_t begin = 0, end = 0;
  bool valid = true;
};

std::vector<CodePoint> decode_utf8(std::string_view s) {
  std::vector<CodePoint> out;
  std::size_t i = 0;
  while (i < s.size()) {
    const auto b = static_cast<unsigned char>(s[i]);
    int n = b < 0x80 ? 1 : (b >> 5) == 0x6 ? 2 : (b >> 4) == 0xE ? 3 : (b >> 3) == 0x1E ? 4 : 0;
    char32_t c = n == 1 ? b : n == 2 ? (b & 0x1F) : n == 3 ? (b & 0x0F) : (b & 0x07);
    bool ok = n > 0 && i + n <= s.size();
    for (int k = 1; ok && k < n; ++k) {
      const auto cb = static_cast<unsigned char>(s[i + k]);
      ok = (cb >> 6) == 0x2;
      c = (c << 6) | (cb & 0x3F);
    }
    if (!ok) {
      out.push_back({0xFFFD, i, i + 1, false});
      ++i;
    } else {
      out.push_back({c, i, i + n, true});
      i += n;
    }
  }
  return out;
}

bool in(char32_t c, char32_t lo, char32_t hi) { return c >= lo && c <= hi; }

bool is_space(char32_t c) {
  return c == ' ' || in(c, 0x09, 0x0D) || in(c, 0x1C, 0x1F) || c == 0x85 || c == 0xA0 ||
         c == 0x1680 || in(c, 0x2000, 0x200A) || c == 0x2028 || c == 0x2029 || c == 0x202F ||
         c == 0x205F || c == 0x3000;
}

bool is_letter(char32_t c) {
  if (c < 0x80) return in(c, 'a', 'z') || in(c, 'A', 'Z');
  return c == 0xAA || c == 0xB5 || c == 0xBA || in(c, 0xC0, 0xD6) || in(c, 0xD8, 0xF6) ||
         in(c, 0xF8, 0x2C1) || in(c, 0x370, 0x373) || in(c, 0x386, 0x3FF) || in(c, 0x400, 0x481) ||
         in(c, 0x48A, 0x52F) || in(c, 0x531, 0x587) || in(c, 0x5D0, 0x5EA) || in(c, 0x620, 0x64A) ||
         in(c, 0x904, 0x939) || in(c, 0xE01, 0xE30) || in(c, 0x1E00, 0x1EFF) ||
         in(c, 0x3041, 0x3096) || in(c, 0x30A1, 0x30FA) || in(c, 0x3400, 0x4DBF) ||
         in(c, 0x4E00, 0x9FFF) || in(c, 0xAC00, 0xD7A3) || in(c, 0xFF21, 0xFF3A) ||
         in(c, 0xFF41, 0xFF5A);
}

bool is_number(char32_t c) {
  if (c < 0x80) return in(c, '0', '9');
  return c == 0xB2 || c == 0xB3 || c == 0xB9 || in(c, 0xBC, 0xBE) || in(c, 0x660, 0x669) ||
         in(c, 0x966, 0x96F) || c == 0x2070 || in(c, 0x2074, 0x2079) || in(c, 0x2080, 0x2089) ||
         in(c, 0x2150, 0x2189) || in(c, 0x2460, 0x249B) || c == 0x3007 || in(c, 0x3021, 0x3029) ||
         in(c, 0xFF10, 0xFF19);
}

char32_t to_lower(char32_t c) {
  if (in(c, 'A', 'Z') || (in(c, 0xC0, 0xDE) && c != 0xD7)) return c + 0x20;
  if (in(c, 0x391, 0x3A9) && c != 0x3A2) return c + 0x20;
  if (in(c, 0x410, 0x42F)) return c + 0x20;
  if (in(c, 0x400, 0x40F)) return c + 0x50;
  // Latin Extended-A: capital and small alternate, the capital even in these two runs and
  // odd in the two between.
  if ((in(c, 0x100, 0x137) || in(c, 0x14A, 0x177)) && c % 2 == 0) return c + 1;
  if ((in(c, 0x139, 0x148) || in(c, 0x179, 0x17E)) && c % 2 == 1) return c + 1;
  if (c == 0x178) return 0xFF;
  return c;
}

//! One pass of HTML unescaping: the five XML entities, &nbsp; and numeric references.
std::string html_unescape(std::string_view s) {
  static const std::pair<std::string_view, std::string_view> named[] = {
      {"amp;", "&"},  {"lt;", "<"},  {"gt;", ">"},         {"quot;", "\""},
      {"apos;", "'"}, {"#39;", "'"}, {"nbsp;", "\xC2\xA0"}};
  std::string out;
  for (std::size_t i = 0; i < s.size(); ++i) {
    if (s[i] != '&') {
      out += s[i];
      continue;
    }
    const std::string_view rest = s.substr(i + 1);
    bool done = false;
    for (const auto& [name, value] : named)
      if (rest.substr(0, name.size()) == name) {
        out += value;
        i += name.size();
        done = true;
        break;
      }
    if (!done && !rest.empty() && rest[0] == '#') {
      const bool hex = rest.size() > 1 && (rest[1] == 'x' || rest[1] == 'X');
      const char* digits = rest.data() + (hex ? 2 : 1);
      std::uint32_t v = 0;
      const auto [end, ec] = std::from_chars(digits, rest.data() + rest.size(), v, hex ? 16 : 10);
      if (ec == std::errc() && end != digits && end < rest.data() + rest.size() && *end == ';' &&
          v > 0 && v <= 0x10FFFF && !in(v, 0xD800, 0xDFFF)) {
        out += utf8(static_cast<char32_t>(v));
        i += static_cast<std::size_t>(end - rest.data()) + 1;
        done = true;
      }
    }
    if (!done) out += '&';
  }
  return out;
}

//! CLIP's bytes_to_unicode: printable bytes stand for themselves, the others for U+0100 on.
std::vector<std::string> byte_unicode_table() {
  std::vector<std::string> table(256);
  int next = 0;
  for (int b = 0; b < 256; ++b) {
    const bool printable = in(b, '!', '~') || in(b, 0xA1, 0xAC) || in(b, 0xAE, 0xFF);
    table[b] = utf8(printable ? static_cast<char32_t>(b) : static_cast<char32_t>(256 + next++));
  }
  return table;
}

//! The bytes in CLIP's vocabulary order: the printable ones first, then the others.
std::vector<int> vocabulary_byte_order() {
  std::vector<int> order, rest;
  for (int b = 0; b < 256; ++b)
    (in(b, '!', '~') || in(b, 0xA1, 0xAC) || in(b, 0xAE, 0xFF) ? order : rest).push_back(b);
  order.insert(order.end(), rest.begin(), rest.end());
  return order;
}

std::string read_merges_file(const std::filesystem::path& path) {
  require_regular_file(path);  // gzopen of a FIFO would block
  std::ifstream probe(path, std::ios::binary);
  if (!probe) throw InvalidInput(path.string() + ": cannot open the CLIP merges file");
  unsigned char magic[2] = {0, 0};
  probe.read(reinterpret_cast<char*>(magic), 2);
  if (!(magic[0] == 0x1F && magic[1] == 0x8B)) {
    probe.seekg(0);
    return {std::istreambuf_iterator<char>(probe), std::istreambuf_iterator<char>()};
  }
  probe.close();
  gzFile f = gzopen(path.c_str(), "rb");
  if (!f) throw InvalidInput(path.string() + ": cannot open the gzip CLIP merges file");
  std::string text;
  char buf[1 << 16];
  int n = 0;
  while ((n = gzread(f, buf, sizeof buf)) > 0) {
    text.append(buf, static_cast<std::size_t>(n));
    if (text.size() > (64u << 20)) {
      gzclose(f);
      throw InvalidInput(path.string() + ": larger than 64 MiB unpacked; not a CLIP merges file");
    }
  }
  const bool failed = n < 0;
  gzclose(f);
  if (failed) throw InvalidInput(path.string() + ": corrupt gzip data");
  return text;
}

}  // namespace

std::string clip_clean_text(std::string_view text) {
  const std::string unescaped = html_unescape(html_unescape(text));
  std::string out;
  bool pending_space = false;
  for (const CodePoint& p : decode_utf8(unescaped)) {
    if (p.valid && is_space(p.c)) {
      pending_space = !out.empty();
      continue;
    }
    if (pending_space) out += ' ';
    pending_space = false;
    if (p.valid)
      out += utf8(to_lower(p.c));
    else
      out += unescaped[p.begin];
  }
  return out;
}

ClipTokenizer::ClipTokenizer(const std::filesystem::path& merges_file) {
  build(read_merges_file(merges_file), merges_file.string());
  if (ranks_.size() < static_cast<std::size_t>(kMerges))
    throw InvalidInput(merges_file.string() + ": " + std::to_string(ranks_.size()) +
                       " merges, CLIP's file has " + std::to_string(kMerges) +
                       " (bpe_simple_vocab_16e6.txt, beside CLIP's code)");
}

ClipTokenizer ClipTokenizer::from_merges_text(std::string_view text, const std::string& origin) {
  ClipTokenizer t;
  t.build(text, origin);
  return t;
}

void ClipTokenizer::build(std::string_view text, const std::string& origin) {
  byte_unicode_ = byte_unicode_table();
  std::vector<std::string> pieces;
  for (const int b : vocabulary_byte_order()) pieces.push_back(byte_unicode_[b]);
  for (int k = 0; k < 256; ++k) pieces.push_back(pieces[k] + "</w>");
  std::size_t pos = text.find('\n');  // the "#version" line
  int rank = 0;
  while (pos != std::string_view::npos && rank < kMerges) {
    const std::size_t start = pos + 1;
    pos = text.find('\n', start);
    std::string_view line =
        text.substr(start, pos == std::string_view::npos ? std::string_view::npos : pos - start);
    if (!line.empty() && line.back() == '\r') line.remove_suffix(1);
    if (line.empty()) continue;
    const std::size_t space = line.find(' ');
    if (space == std::string_view::npos || space == 0 || space + 1 >= line.size() ||
        line.find(' ', space + 1) != std::string_view::npos)
      throw InvalidInput(origin + ": merge line " + std::to_string(rank + 2) +
                         " is not two pieces separated by one space");
    ranks_.emplace(std::string(line), rank++);
    pieces.push_back(std::string(line.substr(0, space)) + std::string(line.substr(space + 1)));
  }
  pieces.emplace_back("<|startoftext|>");
  pieces.emplace_back("<|endoftext|>");
  for (std::size_t k = 0; k < pieces.size(); ++k)
    vocab_.emplace(pieces[k], static_cast<std::int32_t>(k));
  start_ = static_cast<std::int32_t>(pieces.size() - 2);
  end_ = static_cast<std::int32_t>(pieces.size() - 1);
}

std::vector<std::string> ClipTokenizer::merge_word(const std::string& word) const {
  // The pieces are UTF-8 characters (one per input byte); the last carries "</w>".
  std::vector<std::string> parts;
  for (const CodePoint& p : decode_utf8(word))
    parts.push_back(word.substr(p.begin, p.end - p.begin));
  if (parts.empty()) return parts;
  parts.back() += "</w>";
  while (parts.size() > 1) {
    int best = INT_MAX;
    std::string first, second;
    for (std::size_t k = 0; k + 1 < parts.size(); ++k) {
      const auto it = ranks_.find(parts[k] + " " + parts[k + 1]);
      if (it != ranks_.end() && it->second < best) {
        best = it->second;
        first = parts[k];
        second = parts[k + 1];
      }
    }
    if (best == INT_MAX) break;
    std::vector<std::string> merged;
    for (std::size_t k = 0; k < parts.size(); ++k) {
      if (k + 1 < parts.size() && parts[k] == first && parts[k + 1] == second) {
        merged.push_back(first + second);
        ++k;
      } else {
        merged.push_back(parts[k]);
      }
    }
    parts = std::move(merged);
  }
  return parts;
}

std::vector<std::int32_t> ClipTokenizer::encode(std::string_view text) const {
  const std::string clean = clip_clean_text(text);
  const std::vector<CodePoint> cps = decode_utf8(clean);
  enum class Kind { space, letter, number, other };
  const auto kind = [&](std::size_t k) {
    const CodePoint& p = cps[k];
    if (!p.valid) return Kind::other;
    return is_space(p.c)    ? Kind::space
           : is_letter(p.c) ? Kind::letter
           : is_number(p.c) ? Kind::number
                            : Kind::other;
  };
  // The pre-tokens of CLIP's pattern, tried in its order at each position: the two special
  // tokens, the contractions, a run of letters, one digit, a run of other symbols.
  static const std::string_view specials[] = {"<|startoftext|>", "<|endoftext|>"};
  static const std::string_view contractions[] = {"'s", "'t", "'re", "'ve", "'m", "'ll", "'d"};
  std::vector<std::int32_t> ids;
  const auto emit_special = [&](std::string_view s) { ids.push_back(vocab_.at(std::string(s))); };
  const auto emit = [&](std::size_t b, std::size_t e) {
    std::string mapped;
    for (std::size_t k = b; k < e; ++k)
      mapped += byte_unicode_[static_cast<unsigned char>(clean[k])];
    for (const std::string& piece : merge_word(mapped)) {
      const auto it = vocab_.find(piece);
      // Every single byte and every merge is in the vocabulary, so this cannot miss.
      if (it != vocab_.end()) ids.push_back(it->second);
    }
  };
  std::size_t k = 0;
  while (k < cps.size()) {
    const std::string_view at = std::string_view(clean).substr(cps[k].begin);
    const auto starts = [&](std::string_view s) { return at.substr(0, s.size()) == s; };
    const auto skip_bytes = [&](std::size_t n) {
      const std::size_t end = cps[k].begin + n;
      while (k < cps.size() && cps[k].begin < end) ++k;
    };
    bool matched = false;
    for (const std::string_view s : specials)
      if (starts(s)) {
        emit_special(s);
        skip_bytes(s.size());
        matched = true;
        break;
      }
    if (matched) continue;
    for (const std::string_view s : contractions)
      if (starts(s)) {
        emit(cps[k].begin, cps[k].begin + s.size());
        skip_bytes(s.size());
        matched = true;
        break;
      }
    if (matched) continue;
    const Kind kk = kind(k);
    if (kk == Kind::space) {
      ++k;
      continue;
    }
    std::size_t e = k + 1;
    if (kk != Kind::number)
      while (e < cps.size() && kind(e) == kk) ++e;
    emit(cps[k].begin, e < cps.size() ? cps[e].begin : clean.size());
    k = e;
  }
  return ids;
}

std::vector<std::int32_t> ClipTokenizer::encode_with_ends(std::string_view text) const {
  std::vector<std::int32_t> ids = {start_};
  const std::vector<std::int32_t> body = encode(text);
  ids.insert(ids.end(), body.begin(), body.end());
  ids.push_back(end_);
  return ids;
}

std::vector<std::int32_t> ClipTokenizer::context(std::string_view text) const {
  std::vector<std::int32_t> ids = encode_with_ends(text);
  if (ids.size() > static_cast<std::size_t>(context_length)) {
    ids.resize(context_length);
    ids.back() = end_;
  }
  ids.resize(context_length, 0);
  return ids;
}

}  // namespace a3syn
