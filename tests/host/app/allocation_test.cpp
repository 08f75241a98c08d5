// SPDX-License-Identifier: MIT
// Proves the per-cycle paths allocate nothing: every form of the global operator new is counted
// (tests/support/alloc_counter) while each path runs for many cycles after set-up.
#include <gtest/gtest.h>

#include "fakes.hpp"
#include "petmoco/app/encoder_interface.hpp"
#include "petmoco/app/ur5_loop.hpp"
#include "petmoco/rt/periodic_task.hpp"
#include "support/alloc_counter.hpp"

namespace petmoco::app {
namespace {

using rt::LatestValue;
using rt::PeriodicTask;
using rt::SimulatedClock;

constexpr std::int64_t kMs = 1'000'000;

long news() { return static_cast<long>(test::allocationCountAllThreads()); }

TEST(AllocationCounter, CountingOperatorNewSeesAnAllocation) {
  const long before = news();
  // Through a volatile pointer, so that the optimizer may not drop the new/delete pair.
  static int* volatile sink = nullptr;
  sink = new int(3);
  delete sink;
  EXPECT_EQ(news() - before, 1);
}

// Each combination of estimator (the paper's moving average, the edge-timing Kalman filters)
// and controller (equation 1, predictive).
class Allocation : public ::testing::TestWithParam<int> {};

TEST_P(Allocation, EncoderInterfaceAndUr5LoopCyclesAllocateNothing) {
  const kin::StringPlatform platform = kin::StringPlatform::proposedGeometry();
  EncoderInterfaceConfig ecfg;
  if (GetParam() & 1) ecfg.estimator = Estimator::kEdgeTimingKalman;
  EncoderInterface encoder(platform, ecfg);
  Ur5LoopConfig lcfg;
  if (GetParam() & 2) lcfg.controller = Ur5Controller::kPredictive;
  Ur5Loop loop(lcfg);
  LatestValue<control::HeadMeasurement> box;
  SimulatedClock clock(0);
  PeriodicTask task(clock, kMs);
  // Prepared samples: a moving pose, so FK iterates and the filters fill and roll over.
  constexpr int kCycles = 2000;
  std::vector<control::EncoderSample> samples;
  samples.reserve(kCycles);
  for (int k = 0; k < kCycles; ++k) {
    const kin::Pose p = kin::Pose::fromXyzRpyDeg(5.0 * std::sin(0.003 * k), 2.0, -1.0,
                                                 3.0 * std::sin(0.002 * k), 0.0, 1.0);
    samples.push_back(test::sampleAt(platform, p, (k + 1) * kMs));
  }
  control::RobotState robot;
  robot.ready = true;
  std::atomic<bool> stop{false};
  std::size_t k = 0;
  const long before = news();
  task.run(
      [&](std::int64_t deadline) {
        box.publish(encoder.process(samples[k++]));
        if (k % 8 == 0) {
          control::HeadMeasurement m;
          box.readLatest(m);
          robot.t_ns = deadline;
          loop.step(robot, &m, deadline);
        }
        return true;
      },
      stop, kCycles);
  // The stop path: operator stop, logging, stop commands.
  loop.requestStop(clock.nowNs());
  control::HeadMeasurement m;
  box.readLatest(m);
  for (int i = 0; i < 100; ++i) loop.step(robot, &m, clock.nowNs());
  const long after = news();
  EXPECT_EQ(after - before, 0);
  EXPECT_EQ(k, static_cast<std::size_t>(kCycles));
  EXPECT_EQ(encoder.counters().fk_failures, 0u);
  EXPECT_TRUE(loop.stopped());
}
INSTANTIATE_TEST_SUITE_P(EstimatorsAndControllers, Allocation, ::testing::Values(0, 1, 2, 3));

}  // namespace
}  // namespace petmoco::app
