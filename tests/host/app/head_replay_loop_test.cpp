// SPDX-License-Identifier: MIT
// The UR3 head-replay loop's stops (docs/safety.md): a robot stream that goes stale, a loop that
// stalls (a step later than one period plus the stale limit: after a stall the replay would jump
// ahead in the trajectory with a fresh state), and a non-finite command each latch stopl for good.
#include "petmoco/app/head_replay_loop.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "fakes.hpp"

namespace petmoco::app {
namespace {

constexpr std::int64_t kMs = 1'000'000;
// 60 Hz, as the loop computes it from the controller's period_s.
const auto kPeriod = static_cast<std::int64_t>(control::HeadReplayConfig{}.period_s * 1e9);

/// 10 mm at 0.5 Hz along x at 60 Hz for 4 s.
motion::Trajectory sine() {
  motion::Trajectory tr;
  tr.rate_hz = 60.0;
  for (int i = 0; i <= 240; ++i) {
    motion::TrajectorySample s;
    s.t = i / 60.0;
    const double w = 2 * 3.14159265358979323846 * 0.5;
    s.pose[0] = 10.0 * std::sin(w * s.t);
    s.velocity[0] = 10.0 * w * std::cos(w * s.t);
    tr.samples.push_back(s);
  }
  return tr;
}

control::RobotState stateAt(std::int64_t t_ns) {
  control::RobotState s;
  s.t_ns = t_ns;
  s.ready = true;
  s.tcp.p_m = Eigen::Vector3d(0.3, 0.1, 0.4);
  return s;
}

struct Fixture {
  motion::Trajectory tr = sine();
  control::HeadReplayConfig cfg;
  control::HeadReplayController controller{tr, stateAt(0).tcp, cfg};
  HeadReplayLoop loop{controller};
  test::FakeRobot robot;
  /// Step k at t with a fresh state (fresh = true) or none.
  const HeadReplayStep& step(std::size_t k, std::int64_t t, bool fresh = true) {
    if (fresh) robot.states.push_back(stateAt(t));
    return loop.runOnce(robot, k, t);
  }
};

bool isStop(const control::RobotCommand& c) { return c.kind == control::RobotCommand::Kind::kStop; }

TEST(HeadReplayLoop, FreshStatesEveryPeriodKeepItMoving) {
  Fixture f;
  for (std::size_t k = 0; k < 120; ++k) {
    const HeadReplayStep& s = f.step(k, static_cast<std::int64_t>(k) * kPeriod);
    EXPECT_EQ(s.command.kind, control::RobotCommand::Kind::kSpeedl) << k;
  }
  EXPECT_FALSE(f.loop.stopped());
  EXPECT_EQ(f.loop.stopReason(), HeadReplayStop::kNone);
}

TEST(HeadReplayLoop, AStaleRobotStreamLatchesStopl) {
  Fixture f;
  std::size_t k = 0;
  for (; k < 10; ++k) f.step(k, static_cast<std::int64_t>(k) * kPeriod);
  const std::int64_t last_fresh = 9 * kPeriod;
  // No state for the stale limit (50 ms = 3 steps): speedl until then, stopl after.
  for (; k < 20; ++k) {
    const std::int64_t t = static_cast<std::int64_t>(k) * kPeriod;
    const HeadReplayStep& s = f.step(k, t, false);
    EXPECT_EQ(isStop(s.command), t - last_fresh > 50 * kMs) << k;
  }
  EXPECT_EQ(f.loop.stopReason(), HeadReplayStop::kRobotStateStale);
  // Latched: fresh states again do not resume it.
  for (; k < 40; ++k)
    EXPECT_TRUE(isStop(f.step(k, static_cast<std::int64_t>(k) * kPeriod).command));
  EXPECT_EQ(f.loop.stopReason(), HeadReplayStop::kRobotStateStale);
}

TEST(HeadReplayLoop, AStallOfTheLoopLatchesStoplAlthoughTheStateIsFresh) {
  // The process was stopped for 2 s (SIGSTOP): the next step's deadline is 120 steps on and a
  // fresh state is waiting. Before this check the replay went on from 2 s later in the
  // trajectory (a jump of the head) with no stop.
  Fixture f;
  std::size_t k = 0;
  for (; k < 10; ++k) f.step(k, static_cast<std::int64_t>(k) * kPeriod);
  k += 120;
  const HeadReplayStep& s = f.step(k, static_cast<std::int64_t>(k) * kPeriod);
  EXPECT_TRUE(s.fresh);
  EXPECT_TRUE(isStop(s.command));
  EXPECT_EQ(f.loop.stopReason(), HeadReplayStop::kLoopStall);
  EXPECT_TRUE(isStop(f.step(k + 1, static_cast<std::int64_t>(k + 1) * kPeriod).command));
}

TEST(HeadReplayLoop, ALateStepWithinTheStaleLimitIsNotAStall) {
  // One period + 50 ms is the limit: a step that late passes, one nanosecond more stops.
  Fixture f;
  f.step(0, 0);
  const std::int64_t t1 = kPeriod + 50 * kMs;
  EXPECT_FALSE(isStop(f.step(1, t1).command));
  EXPECT_FALSE(f.loop.stopped());
  EXPECT_TRUE(isStop(f.step(2, t1 + kPeriod + 50 * kMs + 1).command));
  EXPECT_EQ(f.loop.stopReason(), HeadReplayStop::kLoopStall);
}

TEST(HeadReplayLoop, ANonFiniteCommandLatchesStopl) {
  Fixture f;
  f.step(0, 0);
  control::RobotState bad = stateAt(kPeriod);
  bad.tcp_twist[0] = std::numeric_limits<double>::quiet_NaN();
  bad.tcp.p_m.x() = std::numeric_limits<double>::quiet_NaN();
  f.robot.states.push_back(bad);
  EXPECT_TRUE(isStop(f.loop.runOnce(f.robot, 1, kPeriod).command));
  EXPECT_EQ(f.loop.stopReason(), HeadReplayStop::kNonFiniteCommand);
  EXPECT_TRUE(isStop(f.step(2, 2 * kPeriod).command));
}

}  // namespace
}  // namespace petmoco::app
