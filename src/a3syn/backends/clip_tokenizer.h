#pragma once
// CLIP's byte-level BPE tokenizer (the one CLIP ViT-B/32's text encoder was trained with),
// reading the merges file users have beside their TorchScript model
// (bpe_simple_vocab_16e6.txt, gzipped or not). Text is cleaned as CLIP cleans it: HTML
// entities unescaped, whitespace collapsed, lower-cased; then split into words, numbers (one
// digit each), contractions and runs of other symbols, and each piece is merged pair by pair
// in the merges' order.
//
// Limits (docs/features.md): CLIP also runs ftfy's mojibake repair, which we do not; and
// "letter" and "number" outside ASCII are decided by a table of the common scripts (Latin,
// Greek, Cyrillic, Armenian, Hebrew, Arabic, Devanagari, Thai, CJK, kana, Hangul), not the
// whole Unicode database.
#include <cstdint>
#include <filesystem>
#include <string>
#include <string_view>
#include <unordered_map>
#include <vector>

namespace a3syn {

class ClipTokenizer {
 public:
  static constexpr int context_length = 77;

  //! Reads the merges file (a "#version" line, then one "a b" pair per line). InvalidInput
  //! naming the file when it is unreadable, not gzip or text, or has fewer pairs than CLIP's
  //! 48,894.
  explicit ClipTokenizer(const std::filesystem::path& merges_file);
  //! From the merges themselves, any number of them (tests; at most the first 48,894 lines
  //! after the header are used, as from a file).
  static ClipTokenizer from_merges_text(std::string_view text, const std::string& origin);

  //! The ids of the text's tokens, without start and end tokens.
  std::vector<std::int32_t> encode(std::string_view text) const;
  //! start, encode(text), end: what the reference id sequences hold.
  std::vector<std::int32_t> encode_with_ends(std::string_view text) const;
  //! The text encoder's input: encode_with_ends padded with 0 to context_length. A longer text
  //! keeps its first 76 tokens and ends with the end token (CLIP's truncate = True).
  std::vector<std::int32_t> context(std::string_view text) const;

  std::int32_t start_token() const { return start_; }
  std::int32_t end_token() const { return end_; }
  std::size_t vocabulary_size() const { return vocab_.size(); }

 private:
  ClipTokenizer() = default;
  void build(std::string_view merges_text, const std::string& origin);
  //! The BPE pieces of one pre-token (already mapped byte -> unicode).
  std::vector<std::string> merge_word(const std::string& word) const;

  std::unordered_map<std::string, std::int32_t> vocab_;  //!< piece -> id
  std::unordered_map<std::string, int> ranks_;           //!< "a b" -> merge rank
  std::vector<std::string> byte_unicode_;                //!< byte -> its UTF-8 stand-in
  std::int32_t start_ = 0, end_ = 0;
};

//! CLIP's text cleaning: HTML entities unescaped (twice, as CLIP does), runs of whitespace
//! made one space, trimmed, lower-cased (ASCII and the scripts of the table above).
std::string clip_clean_text(std::string_view text);

}  // namespace a3syn
