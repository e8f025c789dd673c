#pragma once
// The rig a command articulates (fit, bench fit, apply): a file, or the built-in example.
#include <string>

#include "a3syn/asset/load.h"
#include "a3syn/examples/example_quadruped.h"

namespace a3syn::cli {

//! The rigged asset at path; "example" is the built-in procedural quadruped.
inline RiggedAsset load_object(const std::string& path) {
  return path == "example" ? make_example_quadruped() : load_asset(path);
}

}  // namespace a3syn::cli
