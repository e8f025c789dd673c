#pragma once
// Where this build's checkout, build folder, a3syn executable and ../shared are. The paths are
// compiled into test_paths.cpp alone, so every other test object is the same in any clone
// (ccache hits across checkouts: a path in a -D macro would make each test file differ).
#include <filesystem>
#include <string>

namespace a3syn::test {

//! ../shared as configured (A3SYN_SHARED_DIR); shared_dir() lets A3SYN_SHARED override it.
std::filesystem::path configured_shared_dir();
std::filesystem::path binary_dir();
std::filesystem::path source_dir();
//! The a3syn executable of this build.
const std::string& cli_path();
//! An empty folder for one test's files: name plus this process's id under the system's
//! temporary folder, emptied and created anew on every call.
std::filesystem::path temp_dir(const std::string& name);

}  // namespace a3syn::test
