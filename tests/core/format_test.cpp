#include "a3syn/core/format.h"

#include <gtest/gtest.h>

#include <string>

using namespace a3syn;

TEST(Format, PrintfConversions) {
  EXPECT_EQ(format("L_BC %.1f px^2, %d views, %s", 12.345, 4, "kept"),
            "L_BC 12.3 px^2, 4 views, kept");
  EXPECT_EQ(format("%016llx", 0xabcULL), "0000000000000abc");
  EXPECT_EQ(format("%.3g", 1.0 / 3), "0.333");
}

TEST(Format, EmptyResult) { EXPECT_EQ(format("%s", ""), ""); }

// The fixed buffers this replaces cut long messages; the result is sized to fit.
TEST(Format, LongerThanAnyFixedBuffer) {
  const std::string name(1000, 'x');
  const std::string s = format("bone '%s' at %.2f", name.c_str(), 1.5);
  EXPECT_EQ(s.size(), 1000u + 15u);
  EXPECT_EQ(s, "bone '" + name + "' at 1.50");
}
