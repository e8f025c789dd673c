// The summary over seeds (`bench cases --seeds`) against a hand-computed pair of runs.
#include "a3syn/bench/seed_runs.h"

#include <gtest/gtest.h>

#include "a3syn/core/errors.h"

namespace a3syn {
namespace {

using json = nlohmann::json;

json run(double mean, double a, double b) {
  return {{"cases", {{{"id", "a"}, {"joint_error_pct", a}}, {{"id", "b"}, {"joint_error_pct", b}}}},
          {"summary",
           {{"joint_error_pct", mean},
            {"joint_error_pct_median", mean},
            {"joint_error_pct_max", std::max(a, b)},
            {"vertex_error_pct", 2 * mean},
            {"non_collision", 0.99},
            {"contact_grounded", 1.0}}}};
}

TEST(SeedRuns, MeansLowestAndHighestOverTheSeeds) {
  // Seed 0: cases 1% and 3% (mean 2%); seed 4: 2% and 8% (mean 5%).
  const json doc = seeds_document({0, 4}, {run(2, 1, 3), run(5, 2, 8)});
  const json& s = doc["summary"];
  EXPECT_EQ(s["seeds"], 2);
  EXPECT_EQ(s["cases"], 2);
  EXPECT_DOUBLE_EQ(s["joint_error_pct_mean"].get<double>(), 3.5);
  EXPECT_DOUBLE_EQ(s["joint_error_pct_lowest"].get<double>(), 2.0);
  EXPECT_DOUBLE_EQ(s["joint_error_pct_highest"].get<double>(), 5.0);
  EXPECT_DOUBLE_EQ(s["joint_error_pct_max_mean"].get<double>(), 5.5);  // (3 + 8) / 2
  EXPECT_DOUBLE_EQ(s["vertex_error_pct_mean"].get<double>(), 7.0);
  EXPECT_EQ(doc["runs"][1]["folder"], "seed-4");
  EXPECT_EQ(doc["cases"][1]["id"], "b");
  EXPECT_EQ(doc["cases"][1]["joint_error_pct"], json::array({3.0, 8.0}));
  EXPECT_DOUBLE_EQ(doc["cases"][1]["joint_error_pct_mean"].get<double>(), 5.5);
  const std::string md = seeds_markdown(doc);
  EXPECT_NE(md.find("over the seeds 3.50% (lowest 2.00%, highest 5.00%)"), std::string::npos) << md;
  EXPECT_NE(md.find("| b | 3.00 | 8.00 | 5.50 |"), std::string::npos) << md;
  EXPECT_NE(md.find("| **mean** | 3.50% |"), std::string::npos) << md;
}

TEST(SeedRuns, RunsOfOtherCasesOrCountsAreRefused) {
  EXPECT_THROW(seeds_document({}, {}), InvalidInput);
  EXPECT_THROW(seeds_document({0, 1}, {run(2, 1, 3)}), InvalidInput);
  EXPECT_THROW(seeds_document({1, 1}, {run(2, 1, 3), run(2, 1, 3)}), InvalidInput);
  json other = run(2, 1, 3);
  other["cases"][1]["id"] = "c";
  EXPECT_THROW(seeds_document({0, 1}, {run(2, 1, 3), other}), InvalidInput);
}

}  // namespace
}  // namespace a3syn
