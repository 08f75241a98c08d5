// SPDX-License-Identifier: MIT
// The plausibility monitors: string lengths and rates, the head motion the measurement and the
// ring imply, a frozen measurement while the ring moves, a robot that does not follow, and the
// board's velocity against its counts; the safety monitor latches each, and only clear() undoes it.
#include "petmoco/control/plausibility.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace petmoco::control {
namespace {

constexpr std::int64_t kMs = 1'000'000;

HeadMeasurement measurement(const kin::StringPlatform& platform) {
  HeadMeasurement m;
  m.fk_status = kin::FkStatus::kConverged;
  m.lengths_mm = platform.lengths(kin::Pose::identity());
  return m;
}

RobotState robotAt(double x_m, double vx_m_s = 0.0) {
  RobotState r;
  r.ready = true;
  r.tcp.p_m = Eigen::Vector3d(x_m, 0.2, 0.3);
  r.tcp_twist[0] = vx_m_s;
  return r;
}

PlausibilityConfig geometryConfig(const kin::StringPlatform& platform) {
  PlausibilityConfig c;
  stringLengthLimits(platform, 30.0, c);
  return c;
}

class PlausibilityTest : public ::testing::Test {
 protected:
  kin::StringPlatform platform_ = kin::StringPlatform::proposedGeometry();
};

TEST_F(PlausibilityTest, LengthLimitsComeFromTheGeometrysEnvelope) {
  const PlausibilityConfig c = geometryConfig(platform_);
  // Reference: 63-180 mm over the envelope grid, widened by 30 mm.
  EXPECT_NEAR(c.min_length_mm.minCoeff(), 63.0 - 30.0, 1.0);
  EXPECT_NEAR(c.max_length_mm.maxCoeff(), 180.0 + 30.0, 1.0);
}

TEST_F(PlausibilityTest, StringLengthOutsideItsRangeStops) {
  PlausibilityMonitor monitor(geometryConfig(platform_));
  HeadMeasurement m = measurement(platform_);
  EXPECT_EQ(monitor.check(m, robotAt(0), {}, {}).reason, SafetyReason::kNone);
  m.lengths_mm[2] = 500.0;  // a broken string reeling out, or counts from another encoder
  const MeasurementFault f = monitor.check(m, robotAt(0), {}, {});
  EXPECT_EQ(f.reason, SafetyReason::kStringLengthOutOfRange);
  EXPECT_EQ(f.string, 3);
  EXPECT_DOUBLE_EQ(f.value, 500.0);
  m.lengths_mm[2] = std::nan("");
  EXPECT_EQ(monitor.check(m, robotAt(0), {}, {}).reason, SafetyReason::kStringLengthOutOfRange);
}

TEST_F(PlausibilityTest, StringRateBeyondPhysicsStops) {
  PlausibilityMonitor monitor(geometryConfig(platform_));
  HeadMeasurement m = measurement(platform_);
  m.rates_mm_s[4] = -1400.0;
  EXPECT_EQ(monitor.check(m, robotAt(0), {}, {}).reason, SafetyReason::kNone);
  m.rates_mm_s[4] = -1600.0;
  const MeasurementFault f = monitor.check(m, robotAt(0), {}, {});
  EXPECT_EQ(f.reason, SafetyReason::kStringRateOutOfRange);
  EXPECT_EQ(f.string, 5);
}

TEST_F(PlausibilityTest, ImpliedHeadMotionMustHoldThreeCyclesToStop) {
  PlausibilityMonitor monitor(geometryConfig(platform_));
  const HeadMeasurement m = measurement(platform_);
  CompensationTerms fast;
  fast.xdot_d[1] = 0.9;  // m/s: no head moves so fast; a scale or sign error in the chain does
  CompensationTerms slow;
  slow.xdot_d[1] = 0.3;
  // Two cycles over the limit (a filter transient) do not stop.
  EXPECT_EQ(monitor.check(m, robotAt(0), fast, {}).reason, SafetyReason::kNone);
  EXPECT_EQ(monitor.check(m, robotAt(0), fast, {}).reason, SafetyReason::kNone);
  EXPECT_EQ(monitor.check(m, robotAt(0), slow, {}).reason, SafetyReason::kNone);
  EXPECT_EQ(monitor.check(m, robotAt(0), fast, {}).reason, SafetyReason::kNone);
  EXPECT_EQ(monitor.check(m, robotAt(0), fast, {}).reason, SafetyReason::kNone);
  const MeasurementFault f = monitor.check(m, robotAt(0), fast, {});
  EXPECT_EQ(f.reason, SafetyReason::kImplausibleHeadMotion);
  EXPECT_DOUBLE_EQ(f.value, 0.9);
  EXPECT_DOUBLE_EQ(f.limit, 0.7);
  CompensationTerms spin;
  spin.xdot_d[5] = 3.0;  // rad/s
  PlausibilityMonitor other(geometryConfig(platform_));
  for (int k = 0; k < 2; ++k) other.check(m, robotAt(0), spin, {});
  EXPECT_EQ(other.check(m, robotAt(0), spin, {}).reason, SafetyReason::kImplausibleHeadMotion);
}

TEST_F(PlausibilityTest, FrozenMeasurementWhileTheRingMovesStops) {
  PlausibilityMonitor monitor(geometryConfig(platform_));
  const HeadMeasurement m = measurement(platform_);
  // The ring still: identical lengths for ever are a still head, not a fault.
  for (int k = 0; k < 1000; ++k) {
    ASSERT_EQ(monitor.check(m, robotAt(0.1), {}, {}).reason, SafetyReason::kNone);
  }
  // The ring moves 1.2 mm a cycle while not one count changes: stop once past 5 mm.
  MeasurementFault f;
  int cycles = 0;
  for (; cycles < 20 && f.reason == SafetyReason::kNone; ++cycles) {
    f = monitor.check(m, robotAt(0.1 + 0.0012 * (cycles + 1)), {}, {});
  }
  EXPECT_EQ(f.reason, SafetyReason::kMeasurementFrozen);
  EXPECT_EQ(cycles, 5);
  EXPECT_GT(f.value, 5.0);
  // Lengths that change with the motion are not frozen.
  PlausibilityMonitor live(geometryConfig(platform_));
  HeadMeasurement moving = m;
  for (int k = 0; k < 100; ++k) {
    moving.lengths_mm[0] += 1.0 / 60.0;
    ASSERT_EQ(live.check(moving, robotAt(0.001 * k), {}, {}).reason, SafetyReason::kNone);
  }
}

TEST_F(PlausibilityTest, RobotThatDoesNotFollowTheCommandsStops) {
  PlausibilityMonitor monitor(geometryConfig(platform_));
  const HeadMeasurement m = measurement(platform_);
  RobotCommand speedl;
  speedl.kind = RobotCommand::Kind::kSpeedl;
  speedl.twist[0] = 0.2;  // m/s
  // A robot that follows (within the ramp) never trips.
  for (int k = 0; k < 100; ++k) {
    ASSERT_EQ(monitor.check(m, robotAt(0, 0.15), {}, speedl).reason, SafetyReason::kNone);
  }
  // One that stands still: 24 cycles pass, the 25th stops.
  for (int k = 0; k < 24; ++k) {
    ASSERT_EQ(monitor.check(m, robotAt(0, 0.0), {}, speedl).reason, SafetyReason::kNone) << k;
  }
  const MeasurementFault f = monitor.check(m, robotAt(0, 0.0), {}, speedl);
  EXPECT_EQ(f.reason, SafetyReason::kRobotNotFollowing);
  EXPECT_DOUBLE_EQ(f.value, 0.2);
  EXPECT_DOUBLE_EQ(f.limit, 0.05 + 0.5 * 0.2);
  // Moving while told to stop is as bad.
  PlausibilityMonitor other(geometryConfig(platform_));
  RobotCommand still;
  still.kind = RobotCommand::Kind::kSpeedl;
  MeasurementFault g;
  for (int k = 0; k < 25; ++k) g = other.check(m, robotAt(0, 0.3), {}, still);
  EXPECT_EQ(g.reason, SafetyReason::kRobotNotFollowing);
}

EncoderSample sample(std::int64_t t_ns, double position_counts, double rate_cps) {
  EncoderSample s;
  s.t_ns = t_ns;
  for (std::size_t i = 0; i < 6; ++i) {
    s.counts[i] = static_cast<std::int32_t>(std::floor(position_counts));
    s.count_rates_cps[static_cast<int>(i)] = rate_cps;
  }
  s.rates_valid = true;
  return s;
}

TEST(CountRate, AgreesOnAnExactSineAndStopsOnStuckCountsOrVelocity) {
  CountRateMonitor monitor;
  // 2 Hz, 16 mm at 60 counts/mm, the exact velocity: never a fault in 2 s.
  const double a = 16.0 * 60.0;
  const double w = 2.0 * 3.14159265358979323846 * 2.0;
  for (int k = 0; k < 2000; ++k) {
    const double t = 1e-3 * k;
    ASSERT_EQ(monitor.update(sample(k * kMs, a * std::sin(w * t), a * w * std::cos(w * t))).reason,
              SafetyReason::kNone)
        << k;
  }
  // Counts stuck while the board says 3000 counts/s (50 mm/s): a fault within the window.
  CountRateMonitor stuck;
  int k = 0;
  MeasurementFault f;
  for (; k < 100 && f.reason == SafetyReason::kNone; ++k) {
    f = stuck.update(sample(k * kMs, 1000.0, 3000.0));
  }
  EXPECT_EQ(f.reason, SafetyReason::kCountRateMismatch);
  EXPECT_EQ(f.string, 1);
  EXPECT_LE(k, 31);
  // Velocity stuck at 0 while the counts move at 50 mm/s.
  CountRateMonitor dead;
  f = MeasurementFault{};
  for (k = 0; k < 100 && f.reason == SafetyReason::kNone; ++k) {
    f = dead.update(sample(k * kMs, 3.0 * k, 0.0));
  }
  EXPECT_EQ(f.reason, SafetyReason::kCountRateMismatch);
  // Samples without board rates are not checked.
  CountRateMonitor none;
  EncoderSample s = sample(0, 0.0, 0.0);
  s.rates_valid = false;
  for (k = 0; k < 100; ++k) {
    s.t_ns = k * kMs;
    s.counts[0] = 3 * k;
    ASSERT_EQ(none.update(s).reason, SafetyReason::kNone);
  }
}

// A string slowing to a turning point: the edge-timing velocity holds its last value until the
// next edge; the time since the last edge (RUN) caps it, so no fault. With edges still coming
// (RUN short) and the counts stuck, it is one.
TEST(CountRate, AHeldVelocityAtATurningPointIsNotAMismatchButStuckCountsAre) {
  CountRateMonitor turning;
  double run = 0.0;
  for (int k = 0; k < 200; ++k) {
    EncoderSample s = sample(k * kMs, 500.0, 50.0);  // the last period said 50 counts/s
    run += 1e-3;
    for (int i = 0; i < 6; ++i) s.count_run_s[i] = run;
    ASSERT_EQ(turning.update(s).reason, SafetyReason::kNone) << k;
  }
  CountRateMonitor stuck;
  MeasurementFault f;
  for (int k = 0; k < 100 && f.reason == SafetyReason::kNone; ++k) {
    EncoderSample s = sample(k * kMs, 500.0, 3000.0);
    for (int i = 0; i < 6; ++i) s.count_run_s[i] = 0.3e-3;  // edges every 0.3 ms, counts frozen
    f = stuck.update(s);
  }
  EXPECT_EQ(f.reason, SafetyReason::kCountRateMismatch);
}

// Counts and rates are integrated on the board's own clock: host read times that jitter by
// milliseconds (a loaded host) do not make a mismatch, and a reply lost after its snapshot (the
// board's interval shorter than the host's) restarts the window instead.
TEST(CountRate, UsesTheBoardsClockAndSkipsALostSnapshot) {
  CountRateMonitor monitor;
  const double rate = 20000.0;  // counts/s, 333 mm/s
  double board_t = 0.0;
  double pos = 0.0;
  std::int64_t host_t = 0;
  for (int k = 0; k < 300; ++k) {
    const double dt = 1e-3;
    board_t += dt;
    pos += rate * dt;
    host_t += (k % 7 == 0 ? 9 : 1) * kMs;  // the host reads late now and then
    if (k == 150) {
      board_t -= dt;  // this sample's snapshot came after one whose reply was lost
      host_t += kMs;
    }
    EncoderSample s = sample(host_t, pos, rate);
    s.board_time_s = board_t;
    ASSERT_EQ(monitor.update(s).reason, SafetyReason::kNone) << k;
  }
}

// A host stalled for 116 ms while the string moved on (seen in the virtual lab on a loaded
// machine: -44.6 mm/s before and -17.8 mm/s after the gap, but only 43 counts in between, so it
// slowed down and came back meanwhile): the velocities on both sides of the gap say nothing about
// the motion in between, so the interval restarts the window instead of being checked
// (CountRateConfig::max_interval_s). Stuck counts after the stall are still found in one window.
TEST(CountRate, AnIntervalTooLongToIntegrateRestartsTheWindow) {
  auto run = [](const CountRateConfig& config) {
    CountRateMonitor monitor(config);
    MeasurementFault first;
    const double v = -2676.0;  // counts/s, at both ends of the gap
    double pos = 0.0;
    for (int k = 0; k < 300; ++k) {
      if (k > 100 && k < 216) continue;  // no sample for 116 ms
      pos += k == 216 ? -43.0 : v * 1e-3;
      EncoderSample s = sample(k * kMs, pos, v);
      s.board_time_s = 1e-3 * k;
      const MeasurementFault f = monitor.update(s);
      if (first.reason == SafetyReason::kNone) first = f;
    }
    return first;
  };
  EXPECT_EQ(run(CountRateConfig{}).reason, SafetyReason::kNone);
  CountRateConfig unlimited;
  unlimited.max_interval_s = 1.0;  // the stall's interval integrated like any other
  EXPECT_EQ(run(unlimited).reason, SafetyReason::kCountRateMismatch);
  // After a stall the check works again: counts stuck at 3000 counts/s trip within a window.
  CountRateMonitor stuck;
  MeasurementFault f;
  int k = 0;
  for (; k < 200 && f.reason == SafetyReason::kNone; ++k) {
    const std::int64_t t = (k < 10 ? k : k + 116) * kMs;
    EncoderSample s = sample(t, 1000.0, 3000.0);
    s.board_time_s = static_cast<double>(t) * 1e-9;
    f = stuck.update(s);
  }
  EXPECT_EQ(f.reason, SafetyReason::kCountRateMismatch);
  EXPECT_LE(k, 10 + 32);
}

TEST(SafetyMonitorFaults, AMeasurementFaultStopsWithItsReasonValueAndLimit) {
  SafetyMonitor monitor;
  HeadMeasurement m;
  m.t_ns = 0;
  m.fk_status = kin::FkStatus::kConverged;
  m.fault.reason = SafetyReason::kCountRateMismatch;
  m.fault.value = 42.0;
  m.fault.limit = 6.0;
  double clearance = 0.0;
  EXPECT_EQ(monitor.checkMeasurement(&m, kMs, clearance), SafetyReason::kCountRateMismatch);
  EXPECT_DOUBLE_EQ(monitor.firstStop().value, 42.0);
  EXPECT_TRUE(isStop(SafetyReason::kCountRateMismatch));
}

TEST(SafetyMonitorFaults, OnlyAnExplicitClearUndoesAStopAndItIsLogged) {
  SafetyMonitor monitor;
  EXPECT_FALSE(monitor.clear(0)) << "nothing latched";
  double clearance = 0.0;
  monitor.checkMeasurement(nullptr, kMs, clearance);
  ASSERT_TRUE(monitor.stopped());
  // Good input does not release it by itself.
  HeadMeasurement good;
  good.t_ns = 2 * kMs;
  good.fk_status = kin::FkStatus::kConverged;
  monitor.checkMeasurement(&good, 2 * kMs, clearance);
  EXPECT_TRUE(monitor.stopped());
  EXPECT_TRUE(monitor.clear(3 * kMs));
  EXPECT_FALSE(monitor.stopped());
  SafetyEvent e, last;
  while (monitor.log().pop(e)) last = e;
  EXPECT_EQ(last.reason, SafetyReason::kOperatorClear);
  EXPECT_EQ(static_cast<SafetyReason>(static_cast<int>(last.value)), SafetyReason::kNoMeasurement);
  EXPECT_FALSE(isStop(SafetyReason::kOperatorClear));
}

}  // namespace
}  // namespace petmoco::control
