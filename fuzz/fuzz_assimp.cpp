// The assimp path (FBX, COLLADA, OBJ, PLY: what load_asset hands to assimp) on arbitrary bytes,
// then the rig checks and clip sampling as for the glTF target. The first byte picks the
// format, as a file's extension would (the seeds carry it: fuzz_seeds.cpp); the rest is the
// file. Only a3syn's code and what assimp hands it are instrumented: assimp is the Debian
// library, so its own crashes show as crashes without coverage inside it.
#include <array>
#include <string>
#include <vector>

#include "a3syn/asset/assimp_reader.h"
#include "a3syn/rig/clip_sampling.h"
#include "a3syn/rig/rig_checks.h"
#include "fuzz_support.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace a3syn;
  if (size < 1) return 0;
  static const std::array<std::string, 4> kFormats = {"obj", "ply", "fbx", "dae"};
  const std::string& ext = kFormats[data[0] % kFormats.size()];
  return fuzz::run_one([&] {
    const std::vector<std::uint8_t> bytes(data + 1, data + size);
    const RiggedAsset asset =
        read_with_assimp_bytes(bytes, ext, "/nonexistent/a3syn-fuzz/fuzz." + ext);
    check_rig(asset);
    for (const Clip& clip : asset.clips)
      for (double t : {0.0, 0.5 * clip.duration, clip.duration, clip.duration + 1.0})
        sample_clip(asset, clip, t);
  });
}
