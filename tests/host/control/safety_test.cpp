// SPDX-License-Identifier: MIT
// Every safety stop triggered once, with its reason, value and limit logged; clearance by hand.
#include "petmoco/control/safety.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace petmoco::control {
namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr std::int64_t kMs = 1'000'000;

HeadMeasurement goodMeasurement(std::int64_t t_ns) {
  HeadMeasurement m;
  m.t_ns = t_ns;
  m.sequence = 1;
  m.fk_status = kin::FkStatus::kConverged;
  m.filter_ready = true;
  return m;
}

RobotState readyRobot(std::int64_t t_ns) {
  RobotState r;
  r.t_ns = t_ns;
  r.ready = true;
  return r;
}

SafetyEvent onlyEvent(SafetyMonitor& monitor) {
  SafetyEvent e;
  EXPECT_TRUE(monitor.log().pop(e));
  SafetyEvent extra;
  EXPECT_FALSE(monitor.log().pop(extra)) << toString(extra.reason);
  return e;
}

TEST(Clearance, NominalHelmetLeavesBoreRadiusMinusSemiMajorAxis) {
  // 150 - 131.5 = 18.5 mm at nominal; the ellipse sample at angle 0 is the vertex.
  EXPECT_NEAR(boreClearanceMm(kin::Pose::identity(), ClearanceConfig{}), 18.5, 1e-12);
}

TEST(Clearance, TranslationAlongTheMajorAxisEatsTheGap) {
  // Shift +10 mm in x: farthest point is the vertex at 141.5 mm, clearance 8.5 mm.
  const kin::Pose p = kin::Pose::fromXyzRpyDeg(10.0, 0.0, 0.0, 0.0, 0.0, 0.0);
  EXPECT_NEAR(boreClearanceMm(p, ClearanceConfig{}), 8.5, 1e-12);
  // Yaw 90 deg turns the major axis onto y: still 18.5 mm.
  const kin::Pose yawed = kin::Pose::fromXyzRpyDeg(0.0, 0.0, 0.0, 0.0, 0.0, 90.0);
  EXPECT_NEAR(boreClearanceMm(yawed, ClearanceConfig{}), 18.5, 1e-9);
  // Pitch 20 deg shortens the x extent to 131.5 cos 20 = 123.5700 mm: clearance 26.43 mm.
  const kin::Pose pitched = kin::Pose::fromXyzRpyDeg(0.0, 0.0, 0.0, 0.0, 20.0, 0.0);
  EXPECT_NEAR(boreClearanceMm(pitched, ClearanceConfig{}),
              150.0 - 131.5 * std::cos(20.0 * kPi / 180.0), 1e-9);
}

TEST(Safety, NoMeasurementStops) {
  SafetyMonitor monitor;
  double clearance = 0.0;
  EXPECT_EQ(monitor.checkMeasurement(nullptr, 0, clearance), SafetyReason::kNoMeasurement);
  EXPECT_TRUE(monitor.stopped());
  EXPECT_EQ(onlyEvent(monitor).reason, SafetyReason::kNoMeasurement);
}

TEST(Safety, StaleMeasurementStopsWithAgeAndLimitInMs) {
  SafetyMonitor monitor;  // limit 40 ms
  const HeadMeasurement m = goodMeasurement(100 * kMs);
  double clearance = 0.0;
  EXPECT_EQ(monitor.checkMeasurement(&m, 140 * kMs, clearance), SafetyReason::kNone);
  EXPECT_FALSE(monitor.stopped());
  EXPECT_EQ(monitor.checkMeasurement(&m, 145 * kMs, clearance), SafetyReason::kStaleMeasurement);
  const SafetyEvent e = onlyEvent(monitor);
  EXPECT_EQ(e.reason, SafetyReason::kStaleMeasurement);
  EXPECT_DOUBLE_EQ(e.value, 45.0);
  EXPECT_DOUBLE_EQ(e.limit, 40.0);
  EXPECT_EQ(e.t_ns, 145 * kMs);
  EXPECT_STREQ(toString(e.reason), "stale measurement");
}

TEST(Safety, EachFkFailureStatusStops) {
  const std::pair<kin::FkStatus, SafetyReason> cases[] = {
      {kin::FkStatus::kNotConverged, SafetyReason::kFkNotConverged},
      {kin::FkStatus::kImplausible, SafetyReason::kFkImplausible},
      {kin::FkStatus::kNearSingular, SafetyReason::kFkNearSingular},
  };
  for (const auto& [status, reason] : cases) {
    SafetyMonitor monitor;
    HeadMeasurement m = goodMeasurement(0);
    m.fk_status = status;
    double clearance = 0.0;
    EXPECT_EQ(monitor.checkMeasurement(&m, 0, clearance), reason) << kin::toString(status);
    EXPECT_EQ(monitor.firstStop().reason, reason);
  }
}

TEST(Safety, NearSingularMayBeAllowedByConfig) {
  SafetyConfig config;
  config.stop_on_near_singular = false;
  SafetyMonitor monitor(config);
  HeadMeasurement m = goodMeasurement(0);
  m.fk_status = kin::FkStatus::kNearSingular;
  double clearance = 0.0;
  EXPECT_EQ(monitor.checkMeasurement(&m, 0, clearance), SafetyReason::kNone);
}

TEST(Safety, ImplausibleOffsetStops) {
  SafetyMonitor monitor;  // 40 mm, 25 deg
  HeadMeasurement m = goodMeasurement(0);
  m.T_ring_helmet = kin::Pose::fromXyzRpyDeg(0.0, 0.0, -45.0, 0.0, 0.0, 0.0);
  double clearance = 0.0;
  EXPECT_EQ(monitor.checkMeasurement(&m, 0, clearance), SafetyReason::kPoseOutOfRange);
  const SafetyEvent e = onlyEvent(monitor);
  EXPECT_NEAR(e.value, 45.0, 1e-12);
  EXPECT_DOUBLE_EQ(e.limit, 40.0);

  SafetyMonitor rotated;
  m.T_ring_helmet = kin::Pose::fromXyzRpyDeg(0.0, 0.0, 0.0, 30.0, 0.0, 0.0);
  EXPECT_EQ(rotated.checkMeasurement(&m, 0, clearance), SafetyReason::kPoseOutOfRange);
  EXPECT_NEAR(onlyEvent(rotated).value, 30.0, 1e-9);
}

TEST(Safety, ClearanceWarnsOnceThenStops) {
  SafetyMonitor monitor;  // warn < 8 mm, stop < 3 mm
  HeadMeasurement m = goodMeasurement(0);
  double clearance = 0.0;
  // 12 mm in x -> 6.5 mm clearance: a warning, logged once.
  m.T_ring_helmet = kin::Pose::fromXyzRpyDeg(12.0, 0.0, 0.0, 0.0, 0.0, 0.0);
  EXPECT_EQ(monitor.checkMeasurement(&m, 0, clearance), SafetyReason::kNone);
  EXPECT_NEAR(clearance, 6.5, 1e-12);
  EXPECT_EQ(monitor.checkMeasurement(&m, kMs, clearance), SafetyReason::kNone);
  const SafetyEvent warning = onlyEvent(monitor);
  EXPECT_EQ(warning.reason, SafetyReason::kClearanceWarning);
  EXPECT_NEAR(warning.value, 6.5, 1e-12);
  EXPECT_FALSE(monitor.stopped());
  // 16 mm -> 2.5 mm: stop.
  m.T_ring_helmet = kin::Pose::fromXyzRpyDeg(16.0, 0.0, 0.0, 0.0, 0.0, 0.0);
  EXPECT_EQ(monitor.checkMeasurement(&m, 2 * kMs, clearance), SafetyReason::kClearance);
  const SafetyEvent e = onlyEvent(monitor);
  EXPECT_EQ(e.reason, SafetyReason::kClearance);
  EXPECT_NEAR(e.value, 2.5, 1e-12);
  EXPECT_DOUBLE_EQ(e.limit, 3.0);
}

TEST(Safety, RobotNotReadyStaleOrTooFastStops) {
  {
    SafetyMonitor monitor;
    RobotState r = readyRobot(0);
    r.ready = false;
    EXPECT_EQ(monitor.checkRobot(r, 0), SafetyReason::kRobotNotReady);
  }
  {
    SafetyMonitor monitor;  // 50 ms
    EXPECT_EQ(monitor.checkRobot(readyRobot(0), 50 * kMs), SafetyReason::kNone);
    EXPECT_EQ(monitor.checkRobot(readyRobot(0), 51 * kMs), SafetyReason::kRobotStateStale);
    EXPECT_DOUBLE_EQ(onlyEvent(monitor).value, 51.0);
  }
  {
    SafetyMonitor monitor;  // stop above 1.5 x 0.5 = 0.75 m/s
    RobotState r = readyRobot(0);
    r.tcp_twist[0] = 0.6;
    r.tcp_twist[1] = 0.8;  // |v| = 1.0
    EXPECT_EQ(monitor.checkRobot(r, 0), SafetyReason::kTcpSpeed);
    const SafetyEvent e = onlyEvent(monitor);
    EXPECT_NEAR(e.value, 1.0, 1e-12);
    EXPECT_NEAR(e.limit, 0.75, 1e-12);
  }
}

TEST(Safety, NonFiniteCommandStops) {
  SafetyMonitor monitor;
  Vector6 twist = Vector6::Zero();
  twist[4] = std::numeric_limits<double>::infinity();
  EXPECT_EQ(monitor.limitCommand(twist, 0.008, 0), SafetyReason::kNonFiniteCommand);
  EXPECT_TRUE(monitor.stopped());
}

TEST(Safety, SpeedIsClampedKeepingDirection) {
  SafetyConfig config;
  config.max_tcp_accel_m_s2 = 1e9;  // isolate the speed clamp
  config.max_tcp_rot_accel_rad_s2 = 1e9;
  SafetyMonitor monitor(config);
  Vector6 twist = Vector6::Zero();
  twist[0] = 0.6;
  twist[1] = 0.8;  // |v| = 1 m/s -> scaled to 0.5: (0.3, 0.4)
  twist[5] = 3.0;  // -> 1.5 rad/s
  EXPECT_EQ(monitor.limitCommand(twist, 0.008, 0), SafetyReason::kNone);
  EXPECT_NEAR(twist[0], 0.3, 1e-12);
  EXPECT_NEAR(twist[1], 0.4, 1e-12);
  EXPECT_NEAR(twist[5], 1.5, 1e-12);
  EXPECT_FALSE(monitor.stopped());
  EXPECT_EQ(onlyEvent(monitor).reason, SafetyReason::kSpeedLimited);
  EXPECT_EQ(monitor.speedLimitedCycles(), 1u);
}

TEST(Safety, AccelerationIsClampedRelativeToThePreviousCommand) {
  SafetyMonitor monitor;  // 5 m/s^2: at dt 8 ms, |dv| <= 0.04 m/s
  Vector6 twist = Vector6::Zero();
  twist[2] = 0.1;
  EXPECT_EQ(monitor.limitCommand(twist, 0.008, 0), SafetyReason::kNone);
  EXPECT_NEAR(twist[2], 0.04, 1e-12);
  Vector6 next = Vector6::Zero();
  next[2] = 0.1;
  EXPECT_EQ(monitor.limitCommand(next, 0.008, 8 * kMs), SafetyReason::kNone);
  EXPECT_NEAR(next[2], 0.08, 1e-12);
  const SafetyEvent e = onlyEvent(monitor);  // logged on entry only
  EXPECT_EQ(e.reason, SafetyReason::kAccelerationLimited);
  EXPECT_NEAR(e.value, 0.1 / 0.008, 1e-9);
  EXPECT_EQ(monitor.accelerationLimitedCycles(), 2u);
}

TEST(Safety, FirstStopLatchesUntilReset) {
  SafetyMonitor monitor;
  double clearance = 0.0;
  monitor.checkMeasurement(nullptr, 1, clearance);
  RobotState r = readyRobot(0);
  r.ready = false;
  monitor.checkRobot(r, 2);
  EXPECT_EQ(monitor.firstStop().reason, SafetyReason::kNoMeasurement);
  EXPECT_EQ(monitor.log().size(), 2u);
  monitor.reset();
  EXPECT_FALSE(monitor.stopped());
}

TEST(EventLog, KeepsOrderAndCountsDropsWhenFull) {
  EventLog log;
  for (std::size_t i = 0; i < EventLog::kCapacity + 5; ++i) {
    log.push(SafetyEvent{static_cast<std::int64_t>(i), SafetyReason::kSpeedLimited, 0.0, 0.0});
  }
  EXPECT_EQ(log.size(), EventLog::kCapacity);
  EXPECT_EQ(log.dropped(), 5u);
  SafetyEvent e;
  ASSERT_TRUE(log.pop(e));
  EXPECT_EQ(e.t_ns, 0);
  ASSERT_TRUE(log.pop(e));
  EXPECT_EQ(e.t_ns, 1);
}

TEST(SafetyReason, EveryReasonHasANameAndStopsAreClassified) {
  EXPECT_STREQ(toString(SafetyReason::kClearance), "clearance below stop threshold");
  EXPECT_TRUE(isStop(SafetyReason::kOperatorStop));
  EXPECT_FALSE(isStop(SafetyReason::kClearanceWarning));
  EXPECT_FALSE(isStop(SafetyReason::kNone));
}

}  // namespace
}  // namespace petmoco::control
