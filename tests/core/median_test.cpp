// upper_median against hand-computed cases: the middle value of an odd count, the upper of the
// two middle ones of an even count (not their mean), 0 for none; the input order is irrelevant.
#include <gtest/gtest.h>

#include "a3syn/core/median.h"

using namespace a3syn;

TEST(Median, UpperMedianOfHandComputedLists) {
  EXPECT_EQ(upper_median({}), 0.0);
  EXPECT_EQ(upper_median({7.0}), 7.0);
  EXPECT_EQ(upper_median({3.0, 1.0, 2.0}), 2.0);
  EXPECT_EQ(upper_median({4.0, 1.0, 3.0, 2.0}), 3.0);  // sorted 1 2 3 4: index 2
  EXPECT_EQ(upper_median({-5.0, 100.0, 0.5, 0.5, -1.0}), 0.5);
}
