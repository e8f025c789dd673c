// The assimp path (FBX, COLLADA, OBJ, PLY: what load_asset hands to assimp) on arbitrary bytes,
// then the rig checks and clip sampling as for the glTF target. The first byte picks the
// format, as a file's extension would (the seeds carry it: fuzz_seeds.cpp); the rest is the
// file. assimp runs in a child process (asset/assimp_child.h): its crashes are bad input, and
// what is fuzzed here is our side, the parent: the answer over the pipe, the asset rebuilt
// from it and everything after. (Coverage inside the child does not reach libFuzzer; assimp
// is the Debian library, uninstrumented anyway.) A fifth "format" feeds the bytes straight to
// the decoder of that answer (asset_wire.h), which must refuse whatever a broken child sends.
#include <array>
#include <string>
#include <vector>

#include "a3syn/asset/asset_wire.h"
#include "a3syn/asset/assimp_reader.h"
#include "a3syn/rig/clip_sampling.h"
#include "a3syn/rig/rig_checks.h"
#include "fuzz_support.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace a3syn;
  if (size < 1) return 0;
  static const std::array<std::string, 5> kFormats = {"obj", "ply", "fbx", "dae", "wire"};
  const std::string& ext = kFormats[data[0] % kFormats.size()];
  return fuzz::run_one([&] {
    if (ext == "wire") {
      decode_asset(data + 1, size - 1, "/nonexistent/a3syn-fuzz/fuzz.wire");
      return;
    }
    const std::vector<std::uint8_t> bytes(data + 1, data + size);
    // Below libFuzzer's -timeout (10 s): an import that hangs is assimp's, ended here.
    ImportLimits limits;
    limits.wall_seconds = 5;
    limits.cpu_seconds = 5;
    const RiggedAsset asset =
        read_with_assimp_bytes(bytes, ext, "/nonexistent/a3syn-fuzz/fuzz." + ext, limits);
    check_rig(asset);
    for (const Clip& clip : asset.clips)
      for (double t : {0.0, 0.5 * clip.duration, clip.duration, clip.duration + 1.0})
        sample_clip(asset, clip, t);
  });
}
