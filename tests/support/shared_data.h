#pragma once
// Locating ../shared for tests; tests that need it skip with a visible reason when any file
// they read is absent.
#include <gtest/gtest.h>

#include <cstdlib>
#include <filesystem>
#include <initializer_list>
#include <string>
#include <vector>

#include "support/test_paths.h"

namespace a3syn::test {

inline std::filesystem::path shared_dir() {
  if (const char* env = std::getenv("A3SYN_SHARED")) return env;
  return configured_shared_dir();
}

//! Every file under shared/ that a test reads, relative to shared_dir(). Tests that walk a
//! folder (the rigs, the reference poses) or follow benchmark/cases.json read only these.
inline const std::vector<std::string>& shared_manifest() {
  static const std::vector<std::string> files = [] {
    std::vector<std::string> f = {"benchmark/cases.json"};
    for (const char* rig : {"Alpaca", "Cow", "Deer", "Donkey", "Dragon", "Fox", "Horse", "Husky",
                            "KhronosFox", "RobotExpressive", "ShibaInu", "Stag", "Wolf"})
      f.push_back(std::string("assets/rigs/") + rig + ".glb");
    for (const char* scene :
         {"bridge", "chair", "fence", "living_room", "meadow", "rooftop", "stairs", "tree"})
      f.push_back(std::string("assets/scenes/") + scene + ".glb");
    for (const char* ref : {"Horse__Gallop@0.2", "KhronosFox__Survey@1", "KhronosFox__Walk@0.5",
                            "ShibaInu__Eating@0.5", "ShibaInu__Gallop_Jump@0.3"})
      f.push_back(std::string("reference/") + ref + ".json");
    f.push_back("models/clip_bpe_simple_vocab_16e6.txt.gz");
    f.push_back("models/clip_token_vectors.json");
    return f;
  }();
  return files;
}

//! The first of `files` (relative to shared_dir(); none given = the whole manifest) that does
//! not exist, or "" when every one is there.
inline std::string missing_shared_file(std::initializer_list<std::string> files = {}) {
  const std::vector<std::string> list =
      files.size() == 0 ? shared_manifest() : std::vector<std::string>(files);
  for (const std::string& f : list)
    if (!std::filesystem::exists(shared_dir() / f)) return f;
  return "";
}

inline bool shared_available() { return missing_shared_file().empty(); }

}  // namespace a3syn::test

//! Skips the current test, naming the missing file, when one of the shared files it reads
//! (the arguments, relative to shared/; none = every file of the manifest) is absent.
#define A3SYN_REQUIRE_SHARED(...)                                                             \
  do {                                                                                        \
    const std::string a3syn_missing_ = ::a3syn::test::missing_shared_file({__VA_ARGS__});     \
    if (!a3syn_missing_.empty())                                                              \
      GTEST_SKIP() << "shared data: " << (::a3syn::test::shared_dir() / a3syn_missing_)       \
                   << " not found (set A3SYN_SHARED or place ../shared beside the checkout)"; \
  } while (0)
