// A benchmark cases file on arbitrary bytes: the solver's reader and the target's reader, for
// a fixed id and for the first id the file names.
#include <nlohmann/json.hpp>

#include "a3syn/core/json_text.h"
#include "a3syn/pipeline/cases.h"
#include "fuzz_support.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace a3syn;
  const std::string text = fuzz::text(data, size);
  fuzz::run_one([&] {
    const nlohmann::json j = parse_json_text(text, "cases.json");
    std::vector<std::string> ids = {"a"};
    if (j.is_object() && j.contains("cases") && j["cases"].is_array() && !j["cases"].empty() &&
        j["cases"][0].is_object() && j["cases"][0].contains("id") &&
        j["cases"][0]["id"].is_string())
      ids.push_back(j["cases"][0]["id"].get<std::string>());
    for (const std::string& id : ids) {
      fuzz::run_one([&] { case_from_json(j, "cases.json", "/root", id); });
      fuzz::run_one([&] { case_target_from_json(j, "cases.json", id); });
    }
  });
  return 0;
}
