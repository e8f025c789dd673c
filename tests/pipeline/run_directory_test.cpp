// The run directory's resume points: a damaged stage record is redone, never trusted and never
// an error that escapes (a record is a file a user can edit or a crash can cut short).
#include "a3syn/pipeline/run_directory.h"

#include <gtest/gtest.h>

#include <unistd.h>
#include <fstream>
#include <nlohmann/json.hpp>
#include <string>

#include "a3syn/core/json_values.h"

namespace a3syn {
namespace {

namespace fs = std::filesystem;

TEST(RunDirectory, ADamagedStageRecordIsRedone) {
  const fs::path out =
      fs::temp_directory_path() / ("a3syn_run_directory_" + std::to_string(::getpid()));
  fs::remove_all(out);
  fs::remove_all(out.string() + ".partial");
  const fs::path record = fs::path(out.string() + ".partial") / "stages" / "stage1.json";
  {
    RunDirectory dir(out, "key-1");
    dir.save("stage1", {{"steps_done", 3}});
    ASSERT_TRUE(fs::exists(record));
    ASSERT_TRUE(dir.load("stage1").has_value());
    EXPECT_EQ((*dir.load("stage1"))["steps_done"], 3);
    EXPECT_FALSE(dir.load("stage2").has_value());
    // j.value("key", "") threw nlohmann's type_error for a key that is no string.
    for (const char* damaged : {R"({"key": 5, "record": {}})", R"([1, 2])", R"({"key": "key-1"})",
                                R"({"key": ["key-1"], "record": {}})", R"({"key": null})"}) {
      std::ofstream(record) << damaged;
      std::optional<nlohmann::json> loaded;
      EXPECT_NO_THROW(loaded = dir.load("stage1")) << damaged;
      EXPECT_FALSE(loaded.has_value()) << damaged;
    }
    std::ofstream(record) << R"({"key": "key-2", "record": {}})";
    EXPECT_FALSE(dir.load("stage1").has_value()) << "another run's record";
  }
  fs::remove_all(out);
  fs::remove_all(out.string() + ".partial");
}

TEST(JsonValues, StringIsComparesOnlyStrings) {
  using nlohmann::json;
  EXPECT_TRUE(json_string_is(json{{"format", "a"}}, "format", "a"));
  EXPECT_FALSE(json_string_is(json{{"format", "b"}}, "format", "a"));
  EXPECT_FALSE(json_string_is(json{{"format", 1}}, "format", "1"));
  EXPECT_FALSE(json_string_is(json{{"format", json::array({"a"})}}, "format", "a"));
  EXPECT_FALSE(json_string_is(json{{"other", "a"}}, "format", "a"));
  EXPECT_FALSE(json_string_is(json::array({"format", "a"}), "format", "a"));
  EXPECT_FALSE(json_string_is(json("a"), "format", "a"));
  EXPECT_FALSE(json_string_is(json(), "format", "a"));
}

}  // namespace
}  // namespace a3syn
