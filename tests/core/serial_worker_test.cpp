#include "a3syn/core/serial_worker.h"

#include <gtest/gtest.h>

#include <stdexcept>
#include <vector>

namespace a3syn {
namespace {

TEST(SerialWorker, RunsJobsInOrderAndWaits) {
  SerialWorker worker;
  worker.wait();  // nothing posted yet
  std::vector<int> seen;
  for (int i = 0; i < 100; ++i) worker.post([&seen, i] { seen.push_back(i); });
  worker.wait();
  ASSERT_EQ(seen.size(), 100u);
  for (int i = 0; i < 100; ++i) EXPECT_EQ(seen[static_cast<std::size_t>(i)], i);
}

TEST(SerialWorker, FirstErrorSurfacesOnceAndDropsLaterJobs) {
  SerialWorker worker;
  int ran = 0;
  worker.post([&ran] { ++ran; });
  worker.post([] { throw std::runtime_error("first"); });
  worker.post([] { throw std::runtime_error("second"); });
  try {
    worker.wait();
    FAIL() << "wait() did not rethrow";
  } catch (const std::runtime_error& e) {
    EXPECT_STREQ(e.what(), "first");
  }
  EXPECT_EQ(ran, 1);
  worker.wait();  // reported once
  worker.post([&ran] { ++ran; });
  worker.wait();
  EXPECT_EQ(ran, 2);
  worker.post([] { throw std::runtime_error("dropped"); });
  worker.drain();
  worker.wait();
}

TEST(SerialWorker, DestructorWaitsForPostedJobs) {
  int ran = 0;
  {
    SerialWorker worker;
    for (int i = 0; i < 10; ++i) worker.post([&ran] { ++ran; });
  }
  EXPECT_EQ(ran, 10);
}

}  // namespace
}  // namespace a3syn
