// SPDX-License-Identifier: MIT
// UR5 loop: equation 1 reaches the robot as speedl; every stop path ends in a logged stop.
#include "petmoco/app/ur5_loop.hpp"

#include <gtest/gtest.h>

#include "fakes.hpp"

namespace petmoco::app {
namespace {

using rt::LatestValue;
using rt::SimulatedClock;

constexpr std::int64_t kMs = 1'000'000;
using control::RobotCommand;
using control::SafetyReason;

control::RobotState readyRobot(std::int64_t t_ns, std::uint64_t seq = 1) {
  control::RobotState r;
  r.t_ns = t_ns;
  r.sequence = seq;
  r.ready = true;
  return r;
}

control::HeadMeasurement measurement(std::int64_t t_ns) {
  control::HeadMeasurement m;
  m.t_ns = t_ns;
  m.sequence = 7;
  m.fk_status = kin::FkStatus::kConverged;
  m.filter_ready = true;
  m.e_x[0] = 10.0;    // mm
  m.e_xdot[0] = 5.0;  // mm/s
  m.T_ring_helmet = kin::Pose::fromXyzRpyDeg(10.0, 0.0, 0.0, 0.0, 0.0, 0.0);
  return m;
}

SafetyReason firstLoggedStop(Ur5Loop& loop) {
  control::SafetyEvent e;
  while (loop.safety().log().pop(e)) {
    if (control::isStop(e.reason)) return e.reason;
  }
  return SafetyReason::kNone;
}

TEST(Ur5Loop, HealthyCycleSendsEquationOneAsSpeedl) {
  // Same numbers as Compensation.TranslationBelowDeltaMaxUsesPartialFeedForward:
  // 2 * 0.010 + 0.3032653298563167 * 0.005 = 0.0215163266492816 m/s (below the 0.04 m/s step
  // the 5 m/s^2 limit allows in 8 ms).
  Ur5LoopConfig config;
  config.compensation.kp_translation_per_s = 2.0;
  config.compensation.kp_rotation_per_s = 2.0;
  Ur5Loop loop(config);
  const control::HeadMeasurement m = measurement(100 * kMs);
  const Ur5Cycle& c = loop.step(readyRobot(100 * kMs), &m, 101 * kMs);
  EXPECT_EQ(c.command.kind, RobotCommand::Kind::kSpeedl);
  EXPECT_NEAR(c.command.twist[0], 0.0215163266492816, 1e-12);
  EXPECT_NEAR(c.command.twist.tail<5>().norm(), 0.0, 1e-12);
  EXPECT_DOUBLE_EQ(c.command.time_s, 0.032);
  EXPECT_DOUBLE_EQ(c.command.acceleration_m_s2, 5.0);
  EXPECT_EQ(c.reason, SafetyReason::kNone);
  EXPECT_EQ(c.measurement_age_ns, kMs);
  EXPECT_NEAR(c.clearance_mm, 8.5, 1e-12);  // 10 mm along the major axis
  EXPECT_FALSE(loop.stopped());
}

struct StopCase {
  const char* name;
  SafetyReason expected;
};

TEST(Ur5Loop, EveryFaultEndsInALatchedLoggedStop) {
  const std::int64_t now = 200 * kMs;
  for (const StopCase sc : {StopCase{"stale", SafetyReason::kStaleMeasurement},
                            StopCase{"none", SafetyReason::kNoMeasurement},
                            StopCase{"fk", SafetyReason::kFkImplausible},
                            StopCase{"clearance", SafetyReason::kClearance},
                            StopCase{"range", SafetyReason::kPoseOutOfRange},
                            StopCase{"robot", SafetyReason::kRobotNotReady},
                            StopCase{"robot gap", SafetyReason::kRobotStateStale},
                            StopCase{"speed", SafetyReason::kTcpSpeed},
                            StopCase{"nan", SafetyReason::kNonFiniteCommand}}) {
    SCOPED_TRACE(sc.name);
    Ur5Loop loop;
    control::HeadMeasurement m = measurement(now);
    control::RobotState r = readyRobot(now);
    const control::HeadMeasurement* mp = &m;
    switch (sc.expected) {
      case SafetyReason::kStaleMeasurement:
        m.t_ns = now - 41 * kMs;  // past the 40 ms stale limit
        break;
      case SafetyReason::kNoMeasurement:
        mp = nullptr;
        break;
      case SafetyReason::kFkImplausible:
        m.fk_status = kin::FkStatus::kImplausible;
        break;
      case SafetyReason::kClearance:
        m.T_ring_helmet = kin::Pose::fromXyzRpyDeg(16.0, 0.0, 0.0, 0.0, 0.0, 0.0);
        break;
      case SafetyReason::kPoseOutOfRange:
        m.T_ring_helmet = kin::Pose::fromXyzRpyDeg(0.0, 0.0, 41.0, 0.0, 0.0, 0.0);
        break;
      case SafetyReason::kRobotNotReady:
        r.ready = false;
        break;
      case SafetyReason::kRobotStateStale:
        r.t_ns = now - 60 * kMs;
        break;
      case SafetyReason::kTcpSpeed:
        r.tcp_twist[2] = 0.8;
        break;
      case SafetyReason::kNonFiniteCommand:
        r.tcp.rotation(0, 0) = std::nan("");
        break;
      default:
        break;
    }
    const Ur5Cycle& c = loop.step(r, mp, now);
    EXPECT_EQ(c.command.kind, RobotCommand::Kind::kStop);
    EXPECT_TRUE(c.command.twist.isZero());
    EXPECT_EQ(c.reason, sc.expected) << control::toString(c.reason);
    EXPECT_EQ(loop.safety().firstStop().reason, sc.expected);
    EXPECT_EQ(firstLoggedStop(loop), sc.expected);
    // A healthy cycle afterwards still stops: the stop latches.
    const control::HeadMeasurement fresh = measurement(now + 8 * kMs);
    const Ur5Cycle& c2 = loop.step(readyRobot(now + 8 * kMs), &fresh, now + 8 * kMs);
    EXPECT_EQ(c2.command.kind, RobotCommand::Kind::kStop);
    EXPECT_EQ(c2.reason, sc.expected);
  }
}

TEST(Ur5Loop, NonFiniteMeasurementValuesAreCaughtBeforeTheController) {
  Ur5Loop loop;
  control::HeadMeasurement m = measurement(0);
  m.e_xdot[4] = std::nan("");
  const Ur5Cycle& c = loop.step(readyRobot(0), &m, 0);
  EXPECT_EQ(c.command.kind, RobotCommand::Kind::kStop);
  EXPECT_EQ(c.reason, SafetyReason::kNonFiniteMeasurement);
}

TEST(Ur5Loop, OperatorStopLatches) {
  Ur5Loop loop;
  const control::HeadMeasurement m = measurement(0);
  EXPECT_EQ(loop.step(readyRobot(0), &m, 0).command.kind, RobotCommand::Kind::kSpeedl);
  loop.requestStop(kMs);
  const Ur5Cycle& c = loop.step(readyRobot(8 * kMs), &m, 8 * kMs);
  EXPECT_EQ(c.command.kind, RobotCommand::Kind::kStop);
  EXPECT_EQ(c.reason, SafetyReason::kOperatorStop);
}

TEST(Ur5Loop, RunOnceReadsTheLatestMeasurementAndSends) {
  SimulatedClock clock(50 * kMs);
  Ur5Loop loop;
  test::FakeRobot robot;
  LatestValue<control::HeadMeasurement> box;
  box.publish(measurement(48 * kMs));
  box.publish(measurement(49 * kMs));
  robot.states.push_back(readyRobot(50 * kMs));
  ASSERT_TRUE(loop.runOnce(robot, box, clock, 10 * kMs));
  ASSERT_EQ(robot.sent.size(), 1u);
  EXPECT_EQ(robot.sent[0].kind, RobotCommand::Kind::kSpeedl);
  EXPECT_EQ(loop.last().measurement_age_ns, kMs);  // the newer of the two
}

TEST(Ur5Loop, RobotTimeoutSendsStopAndLatches) {
  SimulatedClock clock(0);
  Ur5Loop loop;
  test::FakeRobot robot;  // no states: times out
  LatestValue<control::HeadMeasurement> box;
  EXPECT_FALSE(loop.runOnce(robot, box, clock, 20 * kMs));
  ASSERT_EQ(robot.sent.size(), 1u);
  EXPECT_EQ(robot.sent[0].kind, RobotCommand::Kind::kStop);
  EXPECT_EQ(loop.safety().firstStop().reason, SafetyReason::kRobotStateStale);
}

TEST(Ur5Loop, FailedSendLatchesAStop) {
  SimulatedClock clock(0);
  Ur5Loop loop;
  test::FakeRobot robot;
  robot.send_ok = false;
  LatestValue<control::HeadMeasurement> box;
  box.publish(measurement(0));
  robot.states.push_back(readyRobot(0));
  EXPECT_FALSE(loop.runOnce(robot, box, clock, kMs));
  EXPECT_EQ(loop.safety().firstStop().reason, SafetyReason::kSendFailed);
}

// The host process stalls (SIGSTOP, swap, starvation) for longer than the stale limit: the
// first cycle afterwards stops, every later one stays stopped, and only the operator's clear lets
// the robot move again, from rest within the acceleration limit.
TEST(Ur5Loop, StallLongerThanTheStaleLimitLatchesUntilTheOperatorClears) {
  Ur5Loop loop;
  std::int64_t t = 100 * kMs;
  control::HeadMeasurement m = measurement(t);
  for (int k = 0; k < 5; ++k, t += 8 * kMs) {
    m.t_ns = t;
    ASSERT_EQ(loop.step(readyRobot(t), &m, t).command.kind, RobotCommand::Kind::kSpeedl);
  }
  t += 2000 * kMs;  // two seconds without a cycle; the measurement is fresh again afterwards
  m.t_ns = t;
  const Ur5Cycle& c = loop.step(readyRobot(t), &m, t);
  EXPECT_EQ(c.command.kind, RobotCommand::Kind::kStop);
  EXPECT_EQ(c.reason, SafetyReason::kLoopStall);
  EXPECT_EQ(loop.safety().firstStop().reason, SafetyReason::kLoopStall);
  EXPECT_NEAR(loop.safety().firstStop().value, 2008.0, 1e-9);  // ms
  // Healthy cycles do not release it by themselves.
  for (int k = 0; k < 100; ++k) {
    t += 8 * kMs;
    m.t_ns = t;
    ASSERT_EQ(loop.step(readyRobot(t), &m, t).command.kind, RobotCommand::Kind::kStop) << k;
  }
  EXPECT_TRUE(loop.operatorClear(t + kMs));
  t += 8 * kMs;
  m.t_ns = t;
  const Ur5Cycle& after = loop.step(readyRobot(t), &m, t);
  EXPECT_EQ(after.command.kind, RobotCommand::Kind::kSpeedl);
  // From rest: no more than a dt of the 5 m/s^2 limit at the nominal 8 ms.
  EXPECT_LE(after.command.twist.head<3>().norm(), 5.0 * 0.008 + 1e-12);
  EXPECT_FALSE(loop.operatorClear(t)) << "nothing latched any more";
}

// Packets are counted from the robot's own clock: one lost packet is counted and tolerated; a
// jump beyond the stale limit (a burst read after a stall, packets skipped) stops.
TEST(Ur5Loop, AStopTheApplicationReportsLatchesAndIsLoggedWithItsValue) {
  // petmoco-track reports a log that lost rows (kLogFailed): the loop stops at once and stays
  // stopped with fresh, healthy inputs.
  Ur5Loop loop;
  std::int64_t t = 100 * kMs;
  control::HeadMeasurement m = measurement(t);
  ASSERT_EQ(loop.step(readyRobot(t), &m, t).command.kind, RobotCommand::Kind::kSpeedl);
  loop.reportStop(control::SafetyEvent{t + kMs, SafetyReason::kLogFailed, 3.0, 0.0});
  for (int k = 0; k < 50; ++k) {
    t += 8 * kMs;
    m.t_ns = t;
    ASSERT_EQ(loop.step(readyRobot(t), &m, t).command.kind, RobotCommand::Kind::kStop) << k;
  }
  EXPECT_EQ(loop.safety().firstStop().reason, SafetyReason::kLogFailed);
  EXPECT_EQ(loop.safety().firstStop().value, 3.0);
  EXPECT_EQ(firstLoggedStop(loop), SafetyReason::kLogFailed);
  EXPECT_TRUE(control::isStop(SafetyReason::kLogFailed));
  EXPECT_STREQ(control::toString(SafetyReason::kLogFailed), "log write failed");
}

TEST(Ur5Loop, RobotClockCountsMissedPacketsAndAJumpBeyondTheStaleLimitStops) {
  Ur5Loop loop;
  std::int64_t t = 0;
  double robot_time = 10.0;
  control::HeadMeasurement m = measurement(t);
  auto cycle = [&](double robot_step_s) {
    robot_time += robot_step_s;
    t += 8 * kMs;
    m.t_ns = t;
    control::RobotState r = readyRobot(t);
    r.controller_time_s = robot_time;
    return loop.step(r, &m, t);
  };
  cycle(0.008);
  EXPECT_EQ(cycle(0.008).robot_missed, 0u);
  EXPECT_EQ(cycle(0.016).robot_missed, 1u);  // one packet lost: 16 ms < the 40 ms stale limit
  EXPECT_FALSE(loop.stopped());
  EXPECT_EQ(loop.missedPackets(), 1u);
  const Ur5Cycle& c = cycle(0.008 * 255);  // 254 packets skipped by the host
  EXPECT_EQ(c.robot_missed, 254u);
  EXPECT_EQ(loop.missedPackets(), 255u);
  EXPECT_EQ(c.command.kind, RobotCommand::Kind::kStop);
  EXPECT_EQ(loop.safety().firstStop().reason, SafetyReason::kRobotTimeJump);
}

// A robot stream that stops: the timed-out cycle is a stop row of its own.
TEST(Ur5Loop, RobotTimeoutCycleIsAStopRow) {
  SimulatedClock clock(50 * kMs);
  Ur5Loop loop;
  test::FakeRobot robot;
  LatestValue<control::HeadMeasurement> box;
  box.publish(measurement(49 * kMs));
  robot.states.push_back(readyRobot(50 * kMs));
  ASSERT_TRUE(loop.runOnce(robot, box, clock, 10 * kMs));
  ASSERT_EQ(loop.last().command.kind, RobotCommand::Kind::kSpeedl);
  clock.advanceNs(30 * kMs);
  EXPECT_FALSE(loop.runOnce(robot, box, clock, 10 * kMs));
  const Ur5Cycle& c = loop.last();
  EXPECT_EQ(c.t_ns, 80 * kMs);
  EXPECT_EQ(c.command.kind, RobotCommand::Kind::kStop);
  EXPECT_EQ(c.reason, SafetyReason::kRobotStateStale);
  EXPECT_EQ(robot.sent.back().kind, RobotCommand::Kind::kStop);
}

// The plausibility monitor's stops reach the loop: a measurement fault (the board's velocity
// against its counts) and an implausible implied head motion.
TEST(Ur5Loop, PlausibilityFaultsLatchAStop) {
  {
    Ur5Loop loop;
    control::HeadMeasurement m = measurement(0);
    m.fault.reason = SafetyReason::kCountRateMismatch;
    m.fault.value = 90.0;
    m.fault.limit = 6.0;
    EXPECT_EQ(loop.step(readyRobot(0), &m, kMs).reason, SafetyReason::kCountRateMismatch);
    EXPECT_TRUE(loop.stopped());
  }
  {
    Ur5Loop loop;
    control::HeadMeasurement m = measurement(0);
    m.e_xdot[1] = 2000.0;  // mm/s relative to a still ring: 2 m/s of head motion
    std::int64_t t = 0;
    for (int k = 0; k < 3; ++k, t += 8 * kMs) {
      m.t_ns = t;
      loop.step(readyRobot(t), &m, t);
    }
    EXPECT_EQ(loop.safety().firstStop().reason, SafetyReason::kImplausibleHeadMotion);
  }
}

}  // namespace
}  // namespace petmoco::app
