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
        m.t_ns = now - 21 * kMs;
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

}  // namespace
}  // namespace petmoco::app
