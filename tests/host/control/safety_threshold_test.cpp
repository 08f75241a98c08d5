// SPDX-License-Identifier: MIT
// Every threshold of the safety monitor on both sides: exactly at the limit (no stop, no warning,
// no clamp) and one representable step beyond it (docs/control.md: a stop is "older than",
// "beyond", "below"; equality passes). The limits are set explicitly, not taken from defaults.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <limits>

#include "petmoco/control/safety.hpp"

namespace petmoco::control {
namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr std::int64_t kMs = 1'000'000;
constexpr double kInf = std::numeric_limits<double>::infinity();

SafetyConfig limits() {
  SafetyConfig c;
  c.max_measurement_age_ns = 20 * kMs;
  c.max_robot_gap_ns = 50 * kMs;
  c.max_offset_mm = 40.0;
  c.max_offset_deg = 25.0;
  c.clearance = ClearanceConfig{};
  c.max_tcp_speed_m_s = 0.5;
  c.max_tcp_rot_speed_rad_s = 1.5;
  c.max_tcp_accel_m_s2 = 5.0;
  c.max_tcp_rot_accel_rad_s2 = 20.0;
  c.stop_speed_factor = 1.5;
  return c;
}

HeadMeasurement measurementAt(std::int64_t t_ns, const kin::Pose& pose = kin::Pose::identity()) {
  HeadMeasurement m;
  m.t_ns = t_ns;
  m.sequence = 1;
  m.fk_status = kin::FkStatus::kConverged;
  m.filter_ready = true;
  m.T_ring_helmet = pose;
  return m;
}

SafetyReason checkOnce(const SafetyConfig& config, const HeadMeasurement& m, std::int64_t now_ns) {
  SafetyMonitor monitor(config);
  double clearance = 0.0;
  return monitor.checkMeasurement(&m, now_ns, clearance);
}

RobotState robotAt(std::int64_t t_ns, const Vector6& twist = Vector6::Zero()) {
  RobotState r;
  r.t_ns = t_ns;
  r.ready = true;
  r.tcp_twist = twist;
  return r;
}

TEST(SafetyThreshold, MeasurementAgeEqualToTheLimitPassesOneNanosecondMoreStops) {
  const HeadMeasurement m = measurementAt(100 * kMs);
  EXPECT_EQ(checkOnce(limits(), m, 120 * kMs), SafetyReason::kNone);
  EXPECT_EQ(checkOnce(limits(), m, 120 * kMs + 1), SafetyReason::kStaleMeasurement);
}

TEST(SafetyThreshold, RobotGapEqualToTheLimitPassesOneNanosecondMoreStops) {
  SafetyMonitor at(limits());
  EXPECT_EQ(at.checkRobot(robotAt(10 * kMs), 60 * kMs), SafetyReason::kNone);
  SafetyMonitor over(limits());
  EXPECT_EQ(over.checkRobot(robotAt(10 * kMs), 60 * kMs + 1), SafetyReason::kRobotStateStale);
}

TEST(SafetyThreshold, OffsetEqualToTheLimitPassesTheNextDoubleStops) {
  // Along the ring axis: the bore clearance does not change, only the offset test decides.
  const kin::Pose at = kin::Pose::fromXyzRpyDeg(0.0, 0.0, 40.0, 0.0, 0.0, 0.0);
  ASSERT_EQ(at.translation_mm.norm(), 40.0);
  EXPECT_EQ(checkOnce(limits(), measurementAt(0, at), 0), SafetyReason::kNone);
  const kin::Pose over =
      kin::Pose::fromXyzRpyDeg(0.0, 0.0, std::nextafter(40.0, kInf), 0.0, 0.0, 0.0);
  EXPECT_EQ(checkOnce(limits(), measurementAt(0, over), 0), SafetyReason::kPoseOutOfRange);
}

TEST(SafetyThreshold, AngleEqualToTheLimitPassesALimitOneDoubleLowerStops) {
  // A yaw about the ring axis leaves the ellipse's largest radius as it is (no clearance stop).
  const kin::Pose yawed = kin::Pose::fromXyzRpyDeg(0.0, 0.0, 0.0, 0.0, 0.0, 20.0);
  const double angle_deg = kin::logSo3(yawed.rotation).norm() * 180.0 / kPi;  // as the monitor
  ASSERT_NEAR(angle_deg, 20.0, 1e-9);
  SafetyConfig c = limits();
  c.max_offset_deg = angle_deg;
  EXPECT_EQ(checkOnce(c, measurementAt(0, yawed), 0), SafetyReason::kNone);
  c.max_offset_deg = std::nextafter(angle_deg, -kInf);
  EXPECT_EQ(checkOnce(c, measurementAt(0, yawed), 0), SafetyReason::kPoseOutOfRange);
}

TEST(SafetyThreshold, ClearanceEqualToTheStopPassesAStopOneDoubleHigherStops) {
  const kin::Pose shifted = kin::Pose::fromXyzRpyDeg(12.0, -3.0, 0.0, 0.0, 0.0, 0.0);
  const double clearance = boreClearanceMm(shifted, ClearanceConfig{});
  ASSERT_GT(clearance, 0.0);
  SafetyConfig c = limits();
  c.clearance.warning_mm = clearance;  // equality: no warning either
  c.clearance.stop_mm = clearance;
  {
    SafetyMonitor monitor(c);
    double seen = 0.0;
    const HeadMeasurement m = measurementAt(0, shifted);
    EXPECT_EQ(monitor.checkMeasurement(&m, 0, seen), SafetyReason::kNone);
    EXPECT_EQ(seen, clearance);
    EXPECT_EQ(monitor.log().size(), 0u) << "no warning at equality";
  }
  c.clearance.stop_mm = std::nextafter(clearance, kInf);
  c.clearance.warning_mm = c.clearance.stop_mm + 5.0;
  EXPECT_EQ(checkOnce(c, measurementAt(0, shifted), 0), SafetyReason::kClearance);
}

TEST(SafetyThreshold, ClearanceWarningStartsOneDoubleBelowItsThreshold) {
  const kin::Pose shifted = kin::Pose::fromXyzRpyDeg(12.0, -3.0, 0.0, 0.0, 0.0, 0.0);
  const double clearance = boreClearanceMm(shifted, ClearanceConfig{});
  SafetyConfig c = limits();
  c.clearance.stop_mm = 0.0;
  c.clearance.warning_mm = std::nextafter(clearance, kInf);
  SafetyMonitor monitor(c);
  double seen = 0.0;
  const HeadMeasurement m = measurementAt(0, shifted);
  EXPECT_EQ(monitor.checkMeasurement(&m, 0, seen), SafetyReason::kNone);
  SafetyEvent e;
  ASSERT_TRUE(monitor.log().pop(e));
  EXPECT_EQ(e.reason, SafetyReason::kClearanceWarning);
  EXPECT_FALSE(monitor.stopped());
}

TEST(SafetyThreshold, MeasuredTcpSpeedEqualToTheStopPassesTheNextDoubleStops) {
  const SafetyConfig c = limits();
  const double v_stop = c.stop_speed_factor * c.max_tcp_speed_m_s;
  const double w_stop = c.stop_speed_factor * c.max_tcp_rot_speed_rad_s;
  Vector6 twist = Vector6::Zero();
  twist[1] = v_stop;
  twist[5] = w_stop;
  SafetyMonitor at(c);
  EXPECT_EQ(at.checkRobot(robotAt(0, twist), 0), SafetyReason::kNone);
  twist[1] = std::nextafter(v_stop, kInf);
  SafetyMonitor over_v(c);
  EXPECT_EQ(over_v.checkRobot(robotAt(0, twist), 0), SafetyReason::kTcpSpeed);
  EXPECT_EQ(over_v.firstStop().limit, v_stop);
  twist[1] = v_stop;
  twist[5] = std::nextafter(w_stop, kInf);
  SafetyMonitor over_w(c);
  EXPECT_EQ(over_w.checkRobot(robotAt(0, twist), 0), SafetyReason::kTcpSpeed);
  EXPECT_EQ(over_w.firstStop().limit, w_stop);
}

TEST(SafetyThreshold, CommandAtTheSpeedLimitIsNotClampedTheNextDoubleIs) {
  SafetyConfig c = limits();
  c.max_tcp_accel_m_s2 = 1e9;  // only the speed clamp acts
  c.max_tcp_rot_accel_rad_s2 = 1e9;
  for (int axis : {0, 3}) {
    const double limit = axis == 0 ? c.max_tcp_speed_m_s : c.max_tcp_rot_speed_rad_s;
    SafetyMonitor at(c);
    Vector6 twist = Vector6::Zero();
    twist[axis] = limit;
    EXPECT_EQ(at.limitCommand(twist, 0.008, 0), SafetyReason::kNone);
    EXPECT_EQ(twist[axis], limit);
    EXPECT_EQ(at.speedLimitedCycles(), 0u) << axis;
    SafetyMonitor over(c);
    twist[axis] = std::nextafter(limit, kInf);
    EXPECT_EQ(over.limitCommand(twist, 0.008, 0), SafetyReason::kNone);
    EXPECT_EQ(over.speedLimitedCycles(), 1u) << axis;
    EXPECT_NEAR(twist[axis], limit, 1e-15);
    SafetyEvent e;
    ASSERT_TRUE(over.log().pop(e));
    EXPECT_EQ(e.reason, SafetyReason::kSpeedLimited);
  }
}

TEST(SafetyThreshold, CommandAtTheAccelerationLimitIsNotClampedTheNextDoubleIs) {
  const SafetyConfig c = limits();
  const double dt = 0.008;
  for (int axis : {2, 4}) {
    const double step = axis == 2 ? c.max_tcp_accel_m_s2 * dt : c.max_tcp_rot_accel_rad_s2 * dt;
    SafetyMonitor at(c);
    Vector6 twist = Vector6::Zero();
    twist[axis] = step;  // from rest: a change of exactly a * dt
    EXPECT_EQ(at.limitCommand(twist, dt, 0), SafetyReason::kNone);
    EXPECT_EQ(twist[axis], step);
    EXPECT_EQ(at.accelerationLimitedCycles(), 0u) << axis;
    SafetyMonitor over(c);
    twist[axis] = std::nextafter(step, kInf);
    EXPECT_EQ(over.limitCommand(twist, dt, 0), SafetyReason::kNone);
    EXPECT_EQ(over.accelerationLimitedCycles(), 1u) << axis;
    EXPECT_NEAR(twist[axis], step, 1e-15);
  }
}

TEST(SafetyThreshold, AccelerationIsLimitedByTheNormOfTheChangeNotPerAxis) {
  // A diagonal change of 0.8 a dt on each of two axes: each axis alone is under the limit, the
  // norm (0.8 sqrt 2 = 1.13) is over it, so the change is scaled to exactly a dt along it.
  const SafetyConfig c = limits();
  const double dt = 0.008;
  const double max_dv = c.max_tcp_accel_m_s2 * dt;
  SafetyMonitor monitor(c);
  Vector6 twist = Vector6::Zero();
  twist[0] = 0.8 * max_dv;
  twist[1] = -0.8 * max_dv;
  monitor.limitCommand(twist, dt, 0);
  EXPECT_EQ(monitor.accelerationLimitedCycles(), 1u);
  EXPECT_NEAR(twist.head<3>().norm(), max_dv, 1e-15);
  EXPECT_NEAR(twist[0], max_dv / std::sqrt(2.0), 1e-15);
  EXPECT_NEAR(twist[1], -max_dv / std::sqrt(2.0), 1e-15);
}

}  // namespace
}  // namespace petmoco::control
