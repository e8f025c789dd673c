// TARGETS.json and PLACEMENT.json (the fit's inputs) on arbitrary bytes, against the example
// quadruped's articulation.
#include <nlohmann/json.hpp>

#include "a3syn/core/json_text.h"
#include "a3syn/examples/example_quadruped.h"
#include "a3syn/optim/targets_io.h"
#include "a3syn/rig/pose.h"
#include "fuzz_support.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace a3syn;
  static const RiggedAsset asset = make_example_quadruped();
  static const Articulation model(asset, rest_state(asset));
  const std::string text = fuzz::text(data, size);
  fuzz::run_one([&] {
    const nlohmann::json j = parse_json_text(text, "fuzz.json");
    fuzz::run_one([&] { parse_targets(j, model, "fuzz.json"); });
    fuzz::run_one([&] { parse_placement(j, model, "fuzz.json"); });
  });
  return 0;
}
