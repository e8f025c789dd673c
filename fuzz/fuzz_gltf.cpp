// The glTF/GLB reader on arbitrary bytes, then what `inspect` and `check` do with a file that
// loads: the rig checks and sampling every clip.
#include <vector>

#include "a3syn/asset/gltf_reader.h"
#include "a3syn/rig/clip_sampling.h"
#include "a3syn/rig/rig_checks.h"
#include "fuzz_support.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace a3syn;
  return fuzz::run_one([&] {
    const std::vector<std::uint8_t> bytes(data, data + size);
    // External URIs resolve against a directory that does not exist: the input is the bytes.
    const RiggedAsset asset = read_gltf_bytes(bytes, "/nonexistent/a3syn-fuzz", "fuzz.glb");
    check_rig(asset);
    for (const Clip& clip : asset.clips)
      for (double t : {0.0, 0.5 * clip.duration, clip.duration, clip.duration + 1.0})
        sample_clip(asset, clip, t);
  });
}
