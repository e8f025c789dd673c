// CLIP's BPE tokenizer: every reference id sequence of shared/models (CLIP's own
// tokenizer's output), and the rules on a small merges table built here.
#include "a3syn/backends/clip_tokenizer.h"

#include <gtest/gtest.h>
#include <zlib.h>

#include <fstream>
#include <nlohmann/json.hpp>

#include "a3syn/core/errors.h"
#include "support/shared_data.h"

namespace a3syn {
namespace {

TEST(ClipTokenizer, ReproducesEveryReferenceSequence) {
  A3SYN_REQUIRE_SHARED("models/clip_token_vectors.json",
                       "models/clip_bpe_simple_vocab_16e6.txt.gz");
  const std::filesystem::path dir = test::shared_dir() / "models";
  const ClipTokenizer tok(dir / "clip_bpe_simple_vocab_16e6.txt.gz");
  EXPECT_EQ(tok.vocabulary_size(), 49408u);
  EXPECT_EQ(tok.start_token(), 49406);
  EXPECT_EQ(tok.end_token(), 49407);
  std::ifstream in(dir / "clip_token_vectors.json");
  const nlohmann::json ref = nlohmann::json::parse(in);
  ASSERT_GE(ref["vectors"].size(), 1u);
  for (const nlohmann::json& v : ref["vectors"]) {
    const std::string text = v["text"];
    EXPECT_EQ(tok.encode_with_ends(text), v["ids"].get<std::vector<std::int32_t>>()) << text;
  }
  EXPECT_EQ(ref["context_length"].get<int>(), ClipTokenizer::context_length);
  const std::vector<std::int32_t> ctx = tok.context("a photo of a cat");
  ASSERT_EQ(ctx.size(), 77u);
  EXPECT_EQ(ctx[6], 49407);
  EXPECT_EQ(ctx[7], 0);
  // A prompt longer than the context keeps 76 tokens and ends with the end token.
  std::string long_text;
  for (int k = 0; k < 100; ++k) long_text += "cat ";
  const std::vector<std::int32_t> cut = tok.context(long_text);
  EXPECT_EQ(cut.size(), 77u);
  EXPECT_EQ(cut.back(), 49407);
  EXPECT_EQ(cut[75], cut[1]);
}

// A table of five merges: "c a", "ca t</w>", "d o", "do g</w>", "' s</w>".
ClipTokenizer small_tokenizer() {
  return ClipTokenizer::from_merges_text("#version: 0.2\nc a\nca t</w>\nd o\ndo g</w>\n' s</w>\n",
                                         "small");
}

TEST(ClipTokenizer, MergesInRankOrderAndSplitsAsClipsPattern) {
  const ClipTokenizer t = small_tokenizer();
  // 256 bytes, 256 end-of-word forms, 5 merges, start, end.
  ASSERT_EQ(t.vocabulary_size(), 256u + 256u + 5u + 2u);
  const std::int32_t cat = 512 + 1, dog = 512 + 3, s = 512 + 4;
  EXPECT_EQ(t.encode("cat"), (std::vector<std::int32_t>{cat}));
  EXPECT_EQ(t.encode("  CAT\t\n dog "), (std::vector<std::int32_t>{cat, dog}));
  // "cats": no "cat s</w>" merge, so ca + t + s</w>: byte ids of 't' and of 's</w>'.
  const std::vector<std::int32_t> cats = t.encode("cats");
  ASSERT_EQ(cats.size(), 3u);
  EXPECT_EQ(cats[0], 512);  // "ca"
  EXPECT_EQ(cats[1], 't' - '!');
  EXPECT_EQ(cats[2], 256 + ('s' - '!'));
  // A contraction is its own piece at the start of a token; digits are one each.
  EXPECT_EQ(t.encode("dog's"), (std::vector<std::int32_t>{dog, s}));
  EXPECT_EQ(t.encode("42").size(), 2u);
  // A run of symbols is one piece: "!!" = '!' then '!</w>'.
  EXPECT_EQ(t.encode("!!"), (std::vector<std::int32_t>{0, 256}));
  // HTML entities are unescaped (twice, as CLIP does), the special tokens kept whole.
  EXPECT_EQ(t.encode("&amp;amp;"), t.encode("&"));
  EXPECT_EQ(t.encode("<|endoftext|>"), (std::vector<std::int32_t>{t.end_token()}));
  // Non-ASCII letters are letters, lower-cased; bytes outside UTF-8 still tokenise.
  EXPECT_EQ(t.encode("\xC3\x89t\xC3\xA9"), t.encode("\xC3\xA9t\xC3\xA9"));
  EXPECT_EQ(t.encode("\xC3\xA9t\xC3\xA9").size(), 5u);  // 2 + 1 + 2 bytes, no merges
  EXPECT_FALSE(t.encode("\xFF\xFE").empty());
  EXPECT_EQ(clip_clean_text("  Two\xC2\xA0 Spaces  "), "two spaces");
}

TEST(ClipTokenizer, BadFilesNameTheFileAndWhatIsWrong) {
  const std::filesystem::path dir = std::filesystem::path(::testing::TempDir());
  const auto message = [](const std::filesystem::path& p) {
    try {
      ClipTokenizer t(p);
    } catch (const InvalidInput& e) {
      return std::string(e.what());
    } catch (const IoError& e) {  // a missing file (core/file_io.h)
      return "IoError: " + std::string(e.what());
    }
    return std::string("no error");
  };
  EXPECT_NE(message(dir / "missing.txt.gz").find("IoError: "), std::string::npos);
  EXPECT_NE(message(dir / "missing.txt.gz").find("missing.txt.gz"), std::string::npos);
  const std::filesystem::path few = dir / "few_merges.txt";
  std::ofstream(few) << "#version: 0.2\nc a\n";
  EXPECT_NE(message(few).find("1 merges"), std::string::npos) << message(few);
  const std::filesystem::path bad = dir / "bad_merges.txt";
  std::ofstream(bad) << "#version: 0.2\nabc\n";
  EXPECT_NE(message(bad).find("merge line 2"), std::string::npos) << message(bad);
  // A gzip file that is cut short.
  const std::filesystem::path gz = dir / "cut.txt.gz";
  {
    gzFile f = gzopen(gz.c_str(), "wb");
    std::string text = "#version: 0.2\n";
    for (int k = 0; k < 2000; ++k) text += "a" + std::to_string(k) + " b\n";
    gzwrite(f, text.data(), static_cast<unsigned>(text.size()));
    gzclose(f);
    std::filesystem::resize_file(gz, std::filesystem::file_size(gz) / 2);
  }
  EXPECT_NE(message(gz).find("cut.txt.gz"), std::string::npos) << message(gz);
}

}  // namespace
}  // namespace a3syn
