// A saved SDF grid on arbitrary bytes, then the queries `sdf --query` and the fit make.
#include <cstring>
#include <vector>

#include "a3syn/scene/sdf_io.h"
#include "fuzz_support.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace a3syn;
  return fuzz::run_one([&] {
    const std::vector<std::uint8_t> bytes(data, data + size);
    const SceneSdf sdf = parse_scene_sdf(bytes, "fuzz.sdf");
    const SdfGrid& g = sdf.grid();
    Vec3 gradient;
    for (const Vec3& p : {g.origin, g.max_corner(), Vec3(0.5 * (g.origin + g.max_corner())),
                          Vec3(g.origin - Vec3::Constant(1e6)), Vec3(Vec3::Constant(1e300))}) {
      sdf.sample(p);
      sdf.sample(p, gradient);
    }
  });
}
