// SPDX-License-Identifier: MIT
// UrController: speedl/stopl/speedj/stopj against closed-form ramps, the paper's ramp lag, every
// safety stop, script rejection, packet versions, and the in-process connection.
#include "petmoco/ursim/controller.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <vector>

#include "petmoco/ur/rt_packet.hpp"
#include "petmoco/ursim/in_process.hpp"

namespace {

using petmoco::ur::RobotState;
using petmoco::ur::SpeedL;
using petmoco::ursim::ControllerConfig;
using petmoco::ursim::InProcessConnection;
using petmoco::ursim::RobotModel;
using petmoco::ursim::StopReason;
using petmoco::ursim::UrController;
namespace sm = petmoco::ur::safety_mode;

constexpr double kDt = 0.008;

ControllerConfig ideal(RobotModel m = RobotModel::kUr5) {
  ControllerConfig c;
  c.robot = m;
  c.servo_time_constant_s = 0.0;
  c.command_latency_s = 0.0;
  return c;
}

double x(const UrController& c) { return c.state().tcp_pose[0]; }
double vx(const UrController& c) { return c.state().tcp_speed[0]; }

TEST(UrController, SpeedLAcceleratesLinearlyThenHolds) {
  // speedl([0.1,0,0,0,0,0], a=0.5, t=10): v(t) = a (t - T0) up to 0.1 m/s (0.2 s), then 0.1;
  // x(t) = a/2 (t - T0)^2, then 0.1 (t - T0 - 0.1). T0: the first cycle after the line arrived.
  UrController c(ideal());
  c.run(0.04);
  const double x0 = x(c);
  c.submitScript("speedl([0.1,0,0,0,0,0],0.5,10)");
  const double T0 = c.time() + kDt;
  for (int k = 0; k < 80; ++k) {
    c.step();
    const double t = c.time() - T0;
    const double v_exp = t <= 0 ? 0.0 : std::min(0.1, 0.5 * t);
    const double x_exp = t <= 0 ? 0.0 : (t <= 0.2 ? 0.25 * t * t : 0.01 + 0.1 * (t - 0.2));
    ASSERT_NEAR(vx(c), v_exp, 1e-9) << "t=" << t;
    ASSERT_NEAR(x(c) - x0, x_exp, 1e-7) << "t=" << t;
    ASSERT_NEAR(c.state().tcp_speed[1], 0.0, 1e-9);
    ASSERT_NEAR(c.state().tcp_speed[2], 0.0, 1e-9);
  }
  // The TCP travels a straight line: y and z stay put.
  EXPECT_EQ(c.state().safety_mode, sm::kNormal);
}

TEST(UrController, SpeedLStopsWithItsDecelerationWhenItsTimeRunsOut) {
  // speedl(0.1 m/s, a = 1, t = 0.5): the program runs for ceil(0.5 / 8 ms) = 63 cycles (0.504 s),
  // then decelerates at 1 m/s^2. Distance: accelerating 0.1 s (5 mm) + holding + stopping 0.1 s
  // (5 mm) = 0.1 * 0.504 = 50.4 mm; the stop takes 0.1 s.
  UrController c(ideal());
  c.run(0.04);
  const double x0 = x(c);
  c.submitScript("speedl([0.1,0,0,0,0,0],1.0,0.5)");
  const double T0 = c.time() + kDt;
  double t_rest = -1;
  for (int k = 0; k < 120; ++k) {
    c.step();
    if (t_rest < 0 && c.time() > T0 + 0.2 && std::fabs(vx(c)) < 1e-12) t_rest = c.time() - T0;
  }
  EXPECT_NEAR(x(c) - x0, 0.0504, 1e-9);
  // Velocities are reported at cycle ends: rest is seen at the first cycle >= 0.1 s later.
  EXPECT_NEAR(t_rest, 0.504 + std::ceil(0.1 / kDt - 1e-9) * kDt, 1e-9);
}

TEST(UrController, StopLDistanceIsVSquaredOverTwoA) {
  UrController c(ideal());
  c.submitScript("speedl([0,0.08,0,0,0,0],2.0,10)");
  c.run(0.5);
  ASSERT_NEAR(c.state().tcp_speed[1], 0.08, 1e-9);
  c.submitScript("stopl(0.4)");
  c.step();  // the stopl takes effect at the next cycle
  const double y0 = c.state().tcp_pose[1];
  c.run(0.5);
  EXPECT_NEAR(c.state().tcp_pose[1] - y0, 0.08 * 0.08 / (2 * 0.4), 1e-6);
  EXPECT_NEAR(c.state().tcp_speed[1], 0.0, 1e-12);
}

TEST(UrController, NewSpeedLReplacesTheRunningOneWithoutStopping) {
  UrController c(ideal());
  c.submitScript("speedl([0.05,0,0,0,0,0],1.0,0.1)");
  c.run(0.1);
  double min_v = 1;
  for (int k = 0; k < 60; ++k) {
    // Re-sent every cycle, as a 125 Hz client does: t = 0.1 never runs out.
    c.submitScript(k < 30 ? "speedl([0.05,0,0,0,0,0],1.0,0.1)"
                          : "speedl([0.02,0,0,0,0,0],1.0,0.1)");
    c.step();
    min_v = std::min(min_v, vx(c));
  }
  EXPECT_NEAR(vx(c), 0.02, 1e-9);
  EXPECT_GT(min_v, 0.02 - 1e-9) << "the switch ramps 50 -> 20 mm/s without passing through rest";
}

TEST(UrController, SpeedLRotatesAboutTheBaseAxes) {
  UrController c(ideal());
  const auto r0 = c.state().tcp_pose;
  c.submitScript("speedl([0,0,0,0,0,0.2],1.0,10)");  // omega_z 0.2 rad/s, aRot = a
  c.run(1.0);
  EXPECT_NEAR(c.state().tcp_speed[5], 0.2, 1e-9);
  EXPECT_NEAR(c.state().tcp_speed[0], 0.0, 1e-9);
  // Position of the TCP origin is unchanged by a pure rotation about it.
  EXPECT_NEAR(c.state().tcp_pose[0], r0[0], 1e-7);
  EXPECT_NEAR(c.state().tcp_pose[2], r0[2], 1e-7);
}

TEST(UrController, SpeedJAndStopJInJointSpace) {
  UrController c(ideal());
  const double q0 = c.state().q_actual[0];
  c.submitScript("speedj([0.5,0,0,0,0,0],1.0,10)");
  c.run(1.0);
  ASSERT_NEAR(c.state().qd_actual[0], 0.5, 1e-9);
  c.submitScript("stopj(2.0)");
  c.run(0.5);
  // 0.5 s accelerating (0.125 rad) + hold until the stopj + 0.0625 rad stopping.
  EXPECT_NEAR(c.state().qd_actual[0], 0.0, 1e-12);
  const double travelled = c.state().q_actual[0] - q0;
  const double t_hold = 1.0 - kDt - 0.5;  // run 1 s, the speedj started one cycle late
  EXPECT_NEAR(travelled, 0.125 + 0.5 * t_hold + 0.5 * kDt + 0.0625, 1e-9);
}

TEST(UrController, MoveJFollowsTheTrapezoidOfItsLeadingJoint) {
  // Leading joint 1.0 rad with a = 1.4 rad/s^2, v = 1.05 rad/s: accelerate 0.75 s (0.39375 rad),
  // cruise, brake 0.75 s; T = 1.0 / 1.05 + 0.75 = 1.70238 s. Joint 2 moves half as far, in step.
  UrController c(ideal());
  auto q1 = c.state().q_actual;
  const auto q0 = q1;
  q1[0] += 1.0;
  q1[1] -= 0.5;
  char line[256];
  std::snprintf(line, sizeof line, "movej([%.17g,%.17g,%.17g,%.17g,%.17g,%.17g], a=1.4, v=1.05)",
                q1[0], q1[1], q1[2], q1[3], q1[4], q1[5]);
  c.submitScript(line);
  c.step();
  const double T0 = c.time();  // read at the start of the next cycle
  const double T = 1.0 / 1.05 + 0.75;
  while (c.time() < T0 + 0.5) c.step();
  double tau = c.time() - T0;
  EXPECT_NEAR(c.state().qd_actual[0], 1.4 * tau, 1e-9);
  EXPECT_NEAR(c.state().q_actual[0] - q0[0], 0.7 * tau * tau, 1e-9);
  while (c.time() < T0 + 0.85) c.step();  // cruising: 0.75 s < tau < T - 0.75 s
  tau = c.time() - T0;
  EXPECT_NEAR(c.state().qd_actual[0], 1.05, 1e-9);
  EXPECT_NEAR(c.state().qd_actual[1], -0.525, 1e-9);
  EXPECT_NEAR(c.state().q_actual[0] - q0[0], 1.05 * (tau - 0.375), 1e-9);
  while (c.time() < T0 + T - 1e-9) {
    EXPECT_NE(c.state().q_actual[0], q1[0]);
    c.step();
  }
  EXPECT_EQ(c.state().q_actual[0], q1[0]) << "arrives in the first cycle at or after T";
  EXPECT_EQ(c.state().q_actual[1], q1[1]);
  EXPECT_EQ(c.state().qd_actual[0], 0.0);
  c.run(0.1);
  EXPECT_EQ(c.state().q_actual, q1);
}

TEST(UrController, MoveJTooShortToReachItsSpeedIsTriangular) {
  // 0.6 rad with a = 1.4 rad/s^2, v = 1.05 rad/s: reaching v takes 0.75 s and 0.39375 rad, so
  // accelerating and braking to v needs 0.7875 rad > 0.6 rad: a triangle, peak a * ta with
  // ta = sqrt(0.6 / 1.4) = 0.6547 s (0.9165 rad/s < v), T = 2 ta = 1.3093 s, no overshoot.
  UrController c(ideal());
  auto q1 = c.state().q_actual;
  const auto q0 = q1;
  q1[0] += 0.6;
  char line[256];
  std::snprintf(line, sizeof line, "movej([%.17g,%.17g,%.17g,%.17g,%.17g,%.17g], a=1.4, v=1.05)",
                q1[0], q1[1], q1[2], q1[3], q1[4], q1[5]);
  c.submitScript(line);
  c.step();
  const double T0 = c.time();
  const double ta = std::sqrt(0.6 / 1.4);
  double peak = 0.0;
  while (c.time() < T0 + 2.0 * ta - 1e-9) {
    peak = std::max(peak, c.state().qd_actual[0]);
    ASSERT_LE(c.state().q_actual[0] - q0[0], 0.6 + 1e-12) << "overshoot at " << c.time() - T0;
    c.step();
  }
  EXPECT_LE(peak, 1.4 * ta + 1e-9);
  EXPECT_GT(peak, 1.4 * (ta - kDt));
  EXPECT_EQ(c.state().q_actual[0], q1[0]) << "arrives in the first cycle at or after 2 ta";
  EXPECT_EQ(c.state().qd_actual[0], 0.0);
}

TEST(UrController, MoveJWithTimeAndShortMoves) {
  UrController c(ideal());
  auto q1 = c.state().q_actual;
  q1[2] += 0.2;
  char line[256];
  std::snprintf(line, sizeof line, "movej([%.17g,%.17g,%.17g,%.17g,%.17g,%.17g],t=2.0)", q1[0],
                q1[1], q1[2], q1[3], q1[4], q1[5]);
  c.submitScript(line);
  c.step();
  const double T0 = c.time();
  c.run(2.0 - kDt);
  EXPECT_NE(c.state().q_actual[2], q1[2]);
  // With t the thirds profile: v = 1.5 d / t = 0.15 rad/s, a = 4.5 d / t^2 = 0.225 rad/s^2; one
  // cycle before the end the joint still moves at a * dt.
  EXPECT_NEAR(c.state().qd_actual[2], 0.225 * kDt, 1e-9);
  c.step();
  EXPECT_NEAR(c.time() - T0, 2.0, 1e-9);
  EXPECT_EQ(c.state().q_actual[2], q1[2]);
  // A move while moving is refused (blending is not modelled).
  c.submitScript("speedj([0.1,0,0,0,0,0],1,1)");
  c.run(0.3);
  const auto rejected = c.scriptsRejected();
  c.submitScript(line);
  c.run(2 * kDt);
  EXPECT_EQ(c.scriptsRejected(), rejected + 1);
}

// The paper's ramp test (section 3.2): a ramp of 80 mm/s up to 200 mm, commanded cycle by cycle
// with speedl of the ramp's velocity; lag = the time shift that best aligns the reported TCP
// position with the ramp (least squares over the trajectory).
double rampLag(const ControllerConfig& cfg, double a) {
  UrController ctl(cfg);
  petmoco::ur::CommandLimits wide;
  wide.max_linear_acceleration = 50.0;
  wide.max_angular_acceleration = 50.0;
  InProcessConnection conn(ctl, wide);
  ctl.run(0.1);
  conn.waitForState({});
  const double x0 = conn.latest().tcp_pose[0];
  const double t0 = conn.latest().time_s;
  std::vector<double> ts, xs;
  const double v = 0.08;
  for (int k = 0; k < 400; ++k) {
    conn.waitForState({});
    const double t = conn.latest().time_s - t0;
    ts.push_back(t);
    xs.push_back(conn.latest().tcp_pose[0] - x0);
    // Feed-forward of a sampled controller: the ramp's mean velocity over the coming cycle.
    const double v_cycle =
        (std::clamp(v * (t + kDt), 0.0, 0.2) - std::clamp(v * t, 0.0, 0.2)) / kDt;
    SpeedL s;
    s.twist = {v_cycle, 0, 0, 0, 0, 0};
    s.acceleration = a;
    s.time_s = 0.1;
    conn.send(s);
    ctl.step();
  }
  auto desired = [&](double t) { return std::clamp(v * t, 0.0, 0.2); };
  double best = 0, best_err = 1e300;
  for (double L = 0; L < 0.06; L += 1e-5) {
    double e = 0;
    for (std::size_t i = 0; i < ts.size(); ++i) {
      const double d = xs[i] - desired(ts[i] - L);
      e += d * d;
    }
    if (e < best_err) {
      best_err = e;
      best = L;
    }
  }
  // speedl controls velocity, not position: the start of the ramp loses v^2/(2a) against the
  // ideal ramp, the stop from 80 via 40 mm/s gains part of it back.
  EXPECT_LE(0.2 - xs.back(), v * v / (2 * a) + 1e-9);
  EXPECT_GE(0.2 - xs.back(), 0.0);
  return best;
}

TEST(UrController, DefaultsShowThePapersSixteenMillisecondRampLag) {
  ControllerConfig cfg;
  cfg.robot = RobotModel::kUr3;  // the paper measured it on the UR3
  const double lag = rampLag(cfg, 10.0);
  RecordProperty("ramp_lag_ms", std::to_string(lag * 1e3));
  EXPECT_NEAR(lag, 0.016, 0.001) << "lag " << lag * 1e3 << " ms";
}

TEST(UrController, RampLagIsOneCyclePlusServoLagPlusHalfTheAccelerationTime) {
  // Closed form of the model: pick-up at the next cycle (8 ms) + servo time constant + v/(2a).
  for (double tau : {0.0, 0.004, 0.010}) {
    for (double a : {2.5, 5.0, 10.0, 40.0}) {
      ControllerConfig cfg;
      cfg.servo_time_constant_s = tau;
      const double expect = kDt + tau + 0.08 / (2 * a);
      EXPECT_NEAR(rampLag(cfg, a), expect, 0.0006) << "tau " << tau << " a " << a;
    }
  }
  ControllerConfig late;
  late.command_latency_s = 0.016;  // two more cycles
  EXPECT_NEAR(rampLag(late, 10.0), kDt + 0.016 + late.servo_time_constant_s + 0.004, 0.0006);
}

TEST(UrController, JointSpeedLimitTriggersAProtectiveStop) {
  UrController c(ideal());
  // 4 rad/s about the tool axis needs joint 6 beyond 180 deg/s.
  c.submitScript("speedl([0,0,0,0,0,4.0],50,1)");
  c.run(0.3);
  EXPECT_EQ(c.state().safety_mode, sm::kProtectiveStop);
  EXPECT_EQ(c.lastStopReason(), StopReason::kJointSpeedLimit);
  for (double qd : c.state().qd_actual) EXPECT_LE(std::fabs(qd), 3.1416);
  c.run(0.5);
  for (double qd : c.state().qd_actual) EXPECT_NEAR(qd, 0.0, 1e-9);
  // Scripts are refused while stopped; the unlock is refused for 5 s.
  const auto rejected = c.scriptsRejected();
  c.submitScript("speedl([0.01,0,0,0,0,0],1,1)");
  c.run(2 * kDt);  // a line is read at the start of the next cycle
  EXPECT_EQ(c.scriptsRejected(), rejected + 1);
  EXPECT_FALSE(c.unlockProtectiveStop());
  EXPECT_NE(c.dashboard("unlock protective stop").find("Cannot unlock"), std::string::npos);
  c.run(5.0);
  EXPECT_EQ(c.dashboard("unlock protective stop"), "Protective stop releasing");
  EXPECT_EQ(c.state().safety_mode, sm::kProtectiveStop) << "reported from the next cycle";
  c.step();
  EXPECT_EQ(c.state().safety_mode, sm::kNormal);
}

TEST(UrController, SingularityTriggersAProtectiveStopBeforeTheElbowStretches) {
  // Start with the elbow at 0.3 rad and pull the TCP away from the base (the home TCP is at -x)
  // slowly enough that no joint reaches its speed limit first: the elbow straightens.
  ControllerConfig cfg = ideal();
  cfg.q_initial = petmoco::ursim::robotSpec(RobotModel::kUr5).q_home;
  cfg.q_initial[2] = 0.3;
  UrController c(cfg);
  c.submitScript("speedl([-0.02,0,0,0,0,0],0.5,30)");
  c.run(12.0);
  EXPECT_EQ(c.state().safety_mode, sm::kProtectiveStop);
  EXPECT_EQ(c.lastStopReason(), StopReason::kSingularity);
  const double q3 = c.state().q_actual[2];
  EXPECT_GT(std::fabs(q3), 0.03) << "stopped short of the stretched elbow";
  EXPECT_LT(std::fabs(q3), 0.3) << "but only after approaching it";
  EXPECT_GT(c.kinematics().conditionNumber(
                Eigen::Map<const petmoco::ursim::Vector6>(c.state().q_target.data())),
            cfg.singularity_condition_limit * 0.8);
  bool logged = false;
  for (const auto& line : c.log()) logged = logged || line.find("singularity") != std::string::npos;
  EXPECT_TRUE(logged);
}

TEST(UrController, JointPositionLimitTriggersAProtectiveStop) {
  // Base at 3 rad/s from 0: it would pass +360 deg after about 2.1 s.
  ControllerConfig cfg = ideal();
  cfg.q_initial = petmoco::ursim::robotSpec(RobotModel::kUr5).q_home;
  UrController c(cfg);
  c.submitScript("speedj([3.0,0,0,0,0,0],10,5)");
  c.run(3.0);
  EXPECT_EQ(c.state().safety_mode, sm::kProtectiveStop);
  EXPECT_EQ(c.lastStopReason(), StopReason::kJointPositionLimit);
  // Detected in the cycle the target crosses the limit (<= 3 rad/s * 8 ms past it); the stop from
  // 3 rad/s at 15 rad/s^2 adds 0.3 rad.
  EXPECT_LT(c.state().q_actual[0], 2 * 3.14159265358979 + 3.0 * kDt + 0.3 + 1e-9);
  EXPECT_GT(c.state().q_actual[0], 2 * 3.14159265358979 + 0.3 - 1e-9);
  EXPECT_NEAR(c.state().qd_actual[0], 0.0, 1e-12);
}

TEST(UrController, InjectedProtectiveStopAbortsTheProgram) {
  UrController c(ideal());
  c.submitScript("speedl([0,0,0.05,0,0,0],1.0,10)");
  c.run(0.5);
  ASSERT_NEAR(c.state().tcp_speed[2], 0.05, 1e-9);
  c.injectProtectiveStop();
  c.step();
  EXPECT_EQ(c.state().safety_mode, sm::kProtectiveStop);
  EXPECT_EQ(c.lastStopReason(), StopReason::kInjectedProtectiveStop);
  c.run(0.5);
  EXPECT_NEAR(c.state().tcp_speed[2], 0.0, 1e-12);
  EXPECT_EQ(c.state().robot_mode, petmoco::ur::robot_mode::kRunning) << "still powered";
}

TEST(UrController, EmergencyStopBrakesPowersOffAndRecovers) {
  ControllerConfig cfg = ideal();
  UrController c(cfg);
  c.submitScript("speedl([0.1,0,0,0,0,0],1.0,10)");
  c.run(0.5);
  c.injectEmergencyStop();
  c.step();
  EXPECT_EQ(c.state().safety_mode, sm::kRobotEmergencyStop);
  c.run(1.0);
  EXPECT_EQ(c.state().robot_mode, petmoco::ur::robot_mode::kPowerOff);
  for (int m : c.state().joint_modes) EXPECT_EQ(m, petmoco::ur::joint_mode::kPowerOff);
  for (double qd : c.state().qd_actual) EXPECT_EQ(qd, 0.0);
  c.submitScript("speedl([0.1,0,0,0,0,0],1.0,10)");
  c.run(2 * kDt);
  EXPECT_GE(c.scriptsRejected(), 1u);
  c.releaseEmergencyStop();
  EXPECT_EQ(c.dashboard("power on"), "Powering on");
  EXPECT_EQ(c.dashboard("brake release"), "Brake releasing");
  c.step();
  EXPECT_EQ(c.state().safety_mode, sm::kNormal);
  EXPECT_EQ(c.state().robot_mode, petmoco::ur::robot_mode::kRunning);
  c.submitScript("speedl([0.1,0,0,0,0,0],1.0,10)");
  c.run(0.5);
  EXPECT_GT(vx(c), 0.05);
}

TEST(UrController, UnknownScriptIsRejectedWithALoggedErrorAndNeverRuns) {
  UrController c(ideal());
  const auto q0 = c.state().q_actual;
  std::vector<std::string> seen;
  c.setLogSink([&](std::string_view l) { seen.emplace_back(l); });
  const char* bad[] = {"movej(p[0.1,0.2,0.3,0,3.14,0],1.0,0.5)",
                       "movel(p[0.1,0.2,0.3,0,3.14,0],a=1.2,v=0.25)",
                       "movej([0,-1.57,1.57,-1.57,-1.57,0],r=0.05)",
                       "def prog():",
                       "textmsg(\"hi\")",
                       "speedl([0.1,0,0],1.0,0.1)",
                       "speedl([0.1,0,0,0,0,0])",
                       "speedl([0.1,0,0,0,0,0],1.0,0.1) junk",
                       "speedl([nan,0,0,0,0,0],1,1)",
                       "stopl(-1)",
                       "set_digital_out(0, True)",
                       "speedl([1e400,0,0,0,0,0],1,1)"};
  for (const char* line : bad) c.submitScript(line);
  c.run(0.2);
  EXPECT_EQ(c.scriptsRejected(), std::size(bad));
  EXPECT_EQ(c.scriptsAccepted(), 0u);
  EXPECT_EQ(seen.size(), std::size(bad));
  for (const auto& l : seen) EXPECT_NE(l.find("error: rejected script"), std::string::npos) << l;
  EXPECT_EQ(c.state().q_actual, q0);
  // Accepted forms: keywords, spaces, sawUniversalRobot's line, bare saw commands.
  c.submitScript("speedl(xd=[0.01, 0, 0, 0, 0, 0], a=1.4, t=0.1)");
  c.submitScript("speedl([0.0100, -0.0050, 0.0000, 0.0000, 0.0000, 0.0010], 1.4000, 0.1)\r");
  c.submitScript("set unlock protective stop");  // refused: not stopped (logged)
  c.submitScript("power on");
  c.run(2 * kDt);
  EXPECT_EQ(c.scriptsAccepted(), 3u);
}

TEST(UrController, EncodesEveryVersionTheClientDecodes) {
  for (petmoco::ur::RtVersion v : petmoco::ur::kAllRtVersions) {
    ControllerConfig cfg = ideal();
    cfg.version = v;
    UrController c(cfg);
    c.run(0.08);
    std::uint8_t buf[petmoco::ur::kMaxRtPacketSize];
    const std::size_t n = c.packet(buf, sizeof buf);
    ASSERT_EQ(n, petmoco::ur::rtPacketSize(v));
    RobotState s;
    ASSERT_EQ(petmoco::ur::decodeRtPacket(buf, n, s), petmoco::ur::DecodeStatus::kOk);
    EXPECT_EQ(s.version, v);
    EXPECT_NEAR(s.time_s, 0.08, 1e-12);
    EXPECT_EQ(s.q_actual, c.state().q_actual);
    EXPECT_EQ(s.tcp_pose, c.state().tcp_pose);
    if (petmoco::ur::isPre3(v)) {
      EXPECT_FALSE(s.has_safety_mode);
      if (s.has_robot_mode) {
        EXPECT_EQ(s.robot_mode, petmoco::ur::robot_mode::kCb2Running);
      }
    } else {
      EXPECT_EQ(s.robot_mode, petmoco::ur::robot_mode::kRunning);
      EXPECT_EQ(s.safety_mode, sm::kNormal);
    }
  }
}

TEST(InProcessConnection, DrivesTheControllerThroughTheClientCodec) {
  UrController c(ideal(RobotModel::kUr3));
  InProcessConnection conn(c);
  ASSERT_TRUE(conn.waitForState({})) << "the initial state (time 0)";
  EXPECT_FALSE(conn.waitForState({})) << "no cycle yet";
  c.step();
  ASSERT_TRUE(conn.waitForState({}));
  EXPECT_FALSE(conn.waitForState({})) << "the same cycle is reported once";
  const double z0 = conn.latest().tcp_pose[2];
  for (int k = 0; k < 100; ++k) {
    SpeedL s;
    s.twist = {0, 0, 0.05, 0, 0, 0};
    s.acceleration = 1.0;
    s.time_s = 0.1;
    ASSERT_TRUE(conn.send(s));
    c.step();
    conn.waitForState({});
  }
  EXPECT_NEAR(conn.latest().tcp_speed[2], 0.05, 1e-9);
  EXPECT_GT(conn.latest().tcp_pose[2] - z0, 0.03);
  EXPECT_EQ(conn.stats().packets, 102u);
  EXPECT_EQ(conn.stats().missed_cycles, 0u);
  c.step();
  c.step();
  conn.waitForState({});
  EXPECT_EQ(conn.stats().missed_cycles, 1u) << "two steps, one look: one cycle unseen";
  // A NaN command is sent as a stop and counted.
  SpeedL bad;
  bad.twist[0] = std::nan("");
  conn.send(bad);
  EXPECT_EQ(conn.stats().commands_replaced_by_stop, 1u);
  EXPECT_EQ(std::string(conn.lastLine()).rfind("stopl(", 0), 0u);
}

TEST(InProcessConnection, RunLoopPacesTheCallbackByPackets) {
  // In lock-step the controller must advance between looks: step it from the callback.
  UrController c(ideal());
  InProcessConnection conn(c);
  int calls = 0;
  const auto exit = petmoco::ur::runLoop(
      conn,
      [&](const RobotState& s, petmoco::ur::Command& cmd) {
        ++calls;
        if (s.time_s >= 0.4 - 1e-9) return false;
        SpeedL sl;
        sl.twist = {0, 0.02, 0, 0, 0, 0};
        sl.acceleration = 1.0;
        cmd = sl;
        c.step();
        return true;
      },
      std::chrono::microseconds(0));
  EXPECT_EQ(exit, petmoco::ur::LoopExit::kStopped);
  EXPECT_EQ(calls, 51);  // t = 0, 8 ms, ..., 400 ms
  EXPECT_EQ(conn.stats().commands_sent, 50u);
  EXPECT_NEAR(c.state().tcp_speed[1], 0.02, 1e-9);
  // Without a new cycle the loop ends with a timeout.
  EXPECT_EQ(petmoco::ur::runLoop(
                conn, [](const RobotState&, petmoco::ur::Command&) { return true; },
                std::chrono::microseconds(0)),
            petmoco::ur::LoopExit::kTimeout);
}

}  // namespace
