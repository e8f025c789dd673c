#include <gtest/gtest.h>

#include <filesystem>
#include <nlohmann/json.hpp>

#include "a3syn/core/errors.h"
#include "a3syn/core/file_io.h"

using namespace a3syn;
namespace fs = std::filesystem;

TEST(FileIo, AtomicWriteCreatesParentsAndLeavesNoTemporary) {
  const fs::path dir = fs::temp_directory_path() / "a3syn_file_io_test";
  fs::remove_all(dir);
  write_file_atomic(dir / "sub" / "x.txt", std::string("hello"));
  EXPECT_EQ(read_file_text(dir / "sub" / "x.txt"), "hello");
  int files = 0;
  for (const auto& e : fs::directory_iterator(dir / "sub")) files += e.is_regular_file();
  EXPECT_EQ(files, 1);
  fs::remove_all(dir);
}

TEST(FileIo, MissingFileNamesThePath) {
  try {
    read_file_bytes("/nonexistent/a3syn/file.glb");
    FAIL() << "expected IoError";
  } catch (const IoError& e) {
    EXPECT_NE(std::string(e.what()).find("/nonexistent/a3syn/file.glb"), std::string::npos);
  }
}

TEST(FileIo, BrokenJsonIsInvalidInputNamingTheFile) {
  const fs::path p = fs::temp_directory_path() / "a3syn_broken.json";
  write_file_atomic(p, std::string("{\"a\": [1, 2"));
  try {
    read_json_file(p);
    FAIL() << "expected InvalidInput";
  } catch (const InvalidInput& e) {
    EXPECT_NE(std::string(e.what()).find("a3syn_broken.json"), std::string::npos);
  }
  fs::remove(p);
}
