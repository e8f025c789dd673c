#include "a3syn/pipeline/result_check.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

namespace a3syn {
namespace {

// The check reads only the placement and the solved parameters.
struct Fixture {
  PreparedScene job;
  PipelineResult result;
  Fixture() {
    job.placement.log_scale = std::log(2.0);
    result.parameters.A.assign(5, Vec3::Zero());
    result.parameters.T = job.placement;
  }
};

TEST(ResultCheck, AScaleThatChangedTenfoldIsAFailureEitherWay) {
  Fixture f;
  EXPECT_TRUE(result_problems(f.job, f.result).empty());
  f.result.parameters.T.log_scale = std::log(2.0 * 9.5);
  EXPECT_TRUE(result_problems(f.job, f.result).empty());
  f.result.parameters.T.log_scale = std::log(2.0 / 9.5);
  EXPECT_TRUE(result_problems(f.job, f.result).empty());
  for (const double change : {10.5, 1.0 / 10.5, 1e-27}) {
    f.result.parameters.T.log_scale = std::log(2.0 * change);
    const std::vector<std::string> p = result_problems(f.job, f.result);
    ASSERT_EQ(p.size(), 1u) << change;
    EXPECT_NE(p[0].find("scale went from 2 to"), std::string::npos) << p[0];
  }
  ResultCheckOptions loose;
  loose.max_scale_change = 20;
  f.result.parameters.T.log_scale = std::log(2.0 * 10.5);
  EXPECT_TRUE(result_problems(f.job, f.result, loose).empty());
}

TEST(ResultCheck, ParametersThatAreNotFiniteAreAFailure) {
  Fixture f;
  f.result.parameters.A[3].y() = std::numeric_limits<double>::quiet_NaN();
  std::vector<std::string> p = result_problems(f.job, f.result);
  ASSERT_EQ(p.size(), 1u);
  EXPECT_NE(p[0].find("not finite"), std::string::npos);
  f.result.parameters.A[3].y() = 0;
  f.result.parameters.T.log_scale = std::numeric_limits<double>::infinity();
  EXPECT_EQ(result_problems(f.job, f.result).size(), 1u);
  f.result.parameters.T.log_scale = f.job.placement.log_scale;
  f.result.parameters.D = {Vec3(0, std::numeric_limits<double>::infinity(), 0)};
  EXPECT_EQ(result_problems(f.job, f.result).size(), 1u);
}

}  // namespace
}  // namespace a3syn
