// SPDX-License-Identifier: MIT
// The streaming filters' push() does not allocate (counted by the tests' counting operator new,
// tests/support).
#include <gtest/gtest.h>

#include "petmoco/filter/moving_average.hpp"
#include "petmoco/filter/savgol.hpp"
#include "support/alloc_counter.hpp"

namespace {

using petmoco::test::allocationCountAllThreads;

TEST(StreamingSavgol, PushDoesNotAllocate) {
  petmoco::filter::StreamingSavgol sg(17, 4, 1, 1.0 / 60.0);
  const auto before = allocationCountAllThreads();
  double acc = 0.0;
  for (int i = 0; i < 1000; ++i) {
    acc += sg.push(0.5 * i);
  }
  sg.reset();
  acc += sg.push(1.0);
  EXPECT_EQ(allocationCountAllThreads(), before);
  EXPECT_NE(acc, 0.0);
}

TEST(MovingAverage, PushDoesNotAllocate) {
  petmoco::filter::MovingAverage ma(30);
  const auto before = allocationCountAllThreads();
  double acc = 0.0;
  for (int i = 0; i < 1000; ++i) {
    acc += ma.push(0.5 * i);
  }
  EXPECT_EQ(allocationCountAllThreads(), before);
  EXPECT_NE(acc, 0.0);
}

// The counter works: constructing a filter allocates its buffers.
TEST(StreamingSavgol, ConstructionAllocatesTheTables) {
  const auto before = allocationCountAllThreads();
  const petmoco::filter::StreamingSavgol sg(17, 4);
  EXPECT_GT(allocationCountAllThreads(), before);
  EXPECT_FALSE(sg.ready());
}

}  // namespace
