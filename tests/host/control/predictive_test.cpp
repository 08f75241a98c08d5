// SPDX-License-Identifier: MIT
// PredictiveCompensator: its response model against the simulator's controller, exact feed-forward
// when nothing is to correct, the effect time of the command, and the bounds of every prediction.
#include "petmoco/control/predictive.hpp"

#include <gtest/gtest.h>

#include <cmath>

namespace {

using petmoco::control::HeadMeasurement;
using petmoco::control::PredictiveCompensator;
using petmoco::control::PredictiveConfig;
using petmoco::control::RobotState;
using petmoco::kin::Vector6;

constexpr std::int64_t kMs = 1'000'000;

HeadMeasurement measurementAt(std::int64_t t_ns) {
  HeadMeasurement m;
  m.t_ns = t_ns;
  m.fk_status = petmoco::kin::FkStatus::kConverged;
  m.filter_ready = true;
  return m;
}

RobotState robotMoving(const Vector6& twist, std::int64_t t_ns) {
  RobotState r;
  r.t_ns = t_ns;
  r.tcp_twist = twist;
  r.tcp_twist_target = twist;
  r.has_target = true;
  r.ready = true;
  return r;
}

// Head and ring move together at constant speed, no pose difference: the command is exactly the
// head's twist (the feed-forward), whatever the gains.
TEST(PredictiveCompensator, PureFeedForwardWhenTheRingAlreadyFollows) {
  PredictiveConfig cfg;
  cfg.kp_translation_per_s = 40.0;
  PredictiveCompensator pc(cfg);
  Vector6 v;
  v << 0.05, -0.02, 0.01, 0.1, 0.0, -0.2;
  for (int k = 0; k < 5; ++k) {
    const std::int64_t now = (k + 1) * 8 * kMs;
    const auto& p = pc.step(measurementAt(now - kMs), robotMoving(v, now), now);
    for (int i = 0; i < 6; ++i) EXPECT_NEAR(p.terms.xdot_c[i], v[i], 1e-9) << i;
    EXPECT_FALSE(p.bounded);
    pc.commandSent(p.terms.tcp_twist);
  }
}

// A pose difference with no motion: the command closes it, and its prediction includes the ring
// motion the command itself will cause (so the command is smaller than K e).
TEST(PredictiveCompensator, TheCommandAccountsForItsOwnEffect) {
  PredictiveConfig cfg;
  cfg.kp_translation_per_s = 15.0;
  PredictiveCompensator pc(cfg);
  HeadMeasurement m = measurementAt(0);
  m.e_x << 10.0, 0, 0, 0, 0, 0;  // 10 mm ahead in x
  const auto& p = pc.step(m, robotMoving(Vector6::Zero(), 0), 0);
  EXPECT_GT(p.terms.xdot_c[0], 0.0);
  EXPECT_LT(p.terms.xdot_c[0], 15.0 * 0.010);
  EXPECT_LT(p.e_predicted[0], 0.010);
  EXPECT_GT(p.e_predicted[0], 0.0);
  // Effect time at 125 Hz: the next cycle start (8 ms) + half a cycle + the servo lag (4 ms).
  EXPECT_NEAR(p.horizon_s, 0.008 + 0.004 + 0.004, 1e-12);
  // At 500 Hz it is 2 + 1 + 4 ms.
  cfg.robot.period_s = 0.002;
  PredictiveCompensator fast(cfg);
  EXPECT_NEAR(fast.step(m, robotMoving(Vector6::Zero(), 0), 0).horizon_s, 0.007, 1e-12);
}

// The response model against the closed form: from rest, a command sent now ramps from the next
// cycle start at a and the ring follows with the servo lag.
TEST(PredictiveCompensator, RingModelMatchesRampAndLag) {
  PredictiveConfig cfg;
  cfg.kp_translation_per_s = 0.0;  // the command is the head's twist alone
  cfg.use_acceleration = false;
  cfg.max_head_accel_m_s2 = 1e9;
  PredictiveCompensator pc(cfg);
  // Head moving at 0.05 m/s relative to a ring at rest.
  HeadMeasurement m = measurementAt(0);
  m.e_xdot << 50.0, 0, 0, 0, 0, 0;  // mm/s
  const auto& p = pc.step(m, robotMoving(Vector6::Zero(), 0), 0);
  ASSERT_NEAR(p.terms.xdot_c[0], 0.05, 1e-12);
  // Horizon 16 ms: the ring does not move for 8 ms, then ramps at 5 m/s^2 (10 ms to 0.05 m/s,
  // so still ramping at 16 ms) behind a 4 ms lag. Closed form of the ramp through the lag over
  // s = 8 ms: x = a (s^2/2 - tau s + tau^2 (1 - exp(-s/tau))).
  const double a = 5.0, tau = 0.004, s = 0.008;
  const double x_ring = a * (s * s / 2 - tau * s + tau * tau * (1 - std::exp(-s / tau)));
  const double x_head = 0.05 * 0.016;
  EXPECT_NEAR(p.e_predicted[0], x_head - x_ring, 2e-7);
}

TEST(PredictiveCompensator, PredictionsAreBoundedAndNonFiniteInputsPropagate) {
  PredictiveConfig cfg;
  PredictiveCompensator pc(cfg);
  HeadMeasurement m = measurementAt(0);
  m.e_xdot << 5000.0, 0, 0, 0, 0, 0;    // 5 m/s: no head moves like that
  m.e_xddot << 1e6, 0, 0, 0, 0, 100.0;  // mm/s^2, rad/s^2
  const auto& p = pc.step(m, robotMoving(Vector6::Zero(), 0), 0);
  EXPECT_TRUE(p.bounded);
  EXPECT_LE(p.terms.xdot_d.head<3>().norm(), cfg.max_head_speed_m_s + 1e-12);
  EXPECT_LE(p.terms.xdot_d.tail<3>().norm(), cfg.max_head_rot_speed_rad_s + 1e-12);
  // An old measurement: the extrapolation stops at the horizon bound.
  HeadMeasurement old = measurementAt(0);
  old.e_xdot << 100.0, 0, 0, 0, 0, 0;
  const auto& q = pc.step(old, robotMoving(Vector6::Zero(), 10'000 * kMs), 10'000 * kMs);
  EXPECT_LE(q.horizon_s, 2 * cfg.max_horizon_s + 1e-12);
  EXPECT_TRUE(std::isfinite(q.e_predicted[0]));
  // NaN in: NaN out (the loop's command check then stops the robot).
  HeadMeasurement bad = measurementAt(0);
  bad.e_x[1] = std::nan("");
  const auto& r = pc.step(bad, robotMoving(Vector6::Zero(), 0), 0);
  EXPECT_FALSE(std::isfinite(r.terms.tcp_twist[1]));
}

}  // namespace
