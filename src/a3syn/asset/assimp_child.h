#pragma once
// assimp in a child process: assimp 5.2's parsers crash on malformed files (SEGVs found by
// fuzz_assimp within a minute) and no guard of ours can stop that in-process. The child
// imports, converts and sends the RiggedAsset back over a pipe (asset_wire.h); the parent
// rebuilds it. A crash, an abort or a limit in the child is bad input naming the file.
#include <cstdint>
#include <functional>
#include <string>

#include "a3syn/asset/asset.h"

namespace a3syn {

struct ImportLimits {
  //! The child's address space (RLIMIT_AS), bytes; 0 = no limit. Not applied in sanitizer
  //! builds, whose shadow memory alone reserves terabytes of address space.
  std::uint64_t address_space_bytes = std::uint64_t{16} << 30;
  //! The child's CPU time (RLIMIT_CPU), seconds; 0 = no limit.
  int cpu_seconds = 300;
  //! How long the parent waits for the whole answer, seconds; 0 = forever.
  int wall_seconds = 600;
};

//! import() run in a forked child. What it throws comes back as the same type and message
//! (InvalidInput, IoError, UnusableRig; std::bad_alloc as InvalidInput "assimp ran out of
//! memory reading <name>"). InvalidInput "assimp crashed reading <name> (signal N)" when the
//! child dies, "... (exit status N)" when it ends without an answer (a sanitizer report), and
//! one naming the limit when it runs past the CPU or wall time.
RiggedAsset import_in_child(const std::function<RiggedAsset()>& import, const std::string& name,
                            const ImportLimits& limits = {});

}  // namespace a3syn
