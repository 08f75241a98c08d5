// SPDX-License-Identifier: MIT
// UrController with more than one axis at a time (docs/ur.md, speedl): a diagonal speedl whose
// acceleration is limited by the norm of the linear change, rotation and translation ramping
// together, the joint speed limit at equality, and a joint limit reached while another joint moves.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>

#include "petmoco/ursim/controller.hpp"

namespace {

using petmoco::ursim::ControllerConfig;
using petmoco::ursim::RobotModel;
using petmoco::ursim::StopReason;
using petmoco::ursim::UrController;
namespace sm = petmoco::ur::safety_mode;

constexpr double kDt = 0.008;

ControllerConfig ideal() {
  ControllerConfig c;
  c.robot = RobotModel::kUr5;
  c.servo_time_constant_s = 0.0;
  c.command_latency_s = 0.0;
  return c;
}

TEST(UrControllerMultiAxis, DiagonalSpeedLAcceleratesAlongTheLineAtTheNormLimit) {
  // speedl([0.06, 0.08, 0, ...], a = 0.5): |v| = 0.1 m/s is reached after 0.1 / 0.5 = 0.2 s, with
  // v(t) = 0.5 t (0.6, 0.8). A per-axis limit would bring y to 0.08 m/s at 0.16 s instead.
  UrController c(ideal());
  c.run(0.04);
  const auto p0 = c.state().tcp_pose;
  c.submitScript("speedl([0.06,0.08,0,0,0,0],0.5,10)");
  const double T0 = c.time() + kDt;
  for (int k = 0; k < 60; ++k) {
    c.step();
    const double t = c.time() - T0;
    const double s = t <= 0 ? 0.0 : std::min(0.1, 0.5 * t);                              // |v|
    const double d = t <= 0 ? 0.0 : (t <= 0.2 ? 0.25 * t * t : 0.01 + 0.1 * (t - 0.2));  // path
    const auto& st = c.state();
    ASSERT_NEAR(st.tcp_speed[0], 0.6 * s, 1e-9) << "t=" << t;
    ASSERT_NEAR(st.tcp_speed[1], 0.8 * s, 1e-9) << "t=" << t;
    ASSERT_NEAR(st.tcp_speed[2], 0.0, 1e-9) << "t=" << t;
    ASSERT_NEAR(st.tcp_pose[0] - p0[0], 0.6 * d, 1e-7) << "t=" << t;
    ASSERT_NEAR(st.tcp_pose[1] - p0[1], 0.8 * d, 1e-7) << "t=" << t;
    ASSERT_NEAR(st.tcp_pose[2] - p0[2], 0.0, 1e-7) << "t=" << t;
  }
  EXPECT_EQ(c.state().safety_mode, sm::kNormal);
}

TEST(UrControllerMultiAxis, RotationAndTranslationRampTogetherAndFinishTogether) {
  // speedl([0.1, 0, 0, 0, 0, 0.5], a = aRot = 0.5): alone the linear part would take 0.2 s and the
  // angular part 1 s; synchronised, both take 1 s (linear at 0.1 m/s^2, angular at 0.5 rad/s^2).
  UrController c(ideal());
  c.run(0.04);
  const auto p0 = c.state().tcp_pose;
  c.submitScript("speedl([0.1,0,0,0,0,0.5],0.5,10)");
  const double T0 = c.time() + kDt;
  for (int k = 0; k < 150; ++k) {
    c.step();
    const double t = c.time() - T0;
    const double f = t <= 0 ? 0.0 : std::min(1.0, t);  // fraction of the ramp
    const double x = t <= 0 ? 0.0 : (t <= 1.0 ? 0.05 * t * t : 0.05 + 0.1 * (t - 1.0));
    const auto& st = c.state();
    ASSERT_NEAR(st.tcp_speed[0], 0.1 * f, 1e-9) << "t=" << t;
    ASSERT_NEAR(st.tcp_speed[5], 0.5 * f, 1e-9) << "t=" << t;
    ASSERT_NEAR(st.tcp_speed[1], 0.0, 1e-9) << "t=" << t;
    ASSERT_NEAR(st.tcp_pose[0] - p0[0], x, 1e-7) << "t=" << t;
    ASSERT_NEAR(st.tcp_pose[1] - p0[1], 0.0, 1e-7) << "t=" << t;
  }
}

TEST(UrControllerMultiAxis, JointSpeedExactlyAtItsLimitRunsTheNextDoubleStops) {
  const double limit = petmoco::ursim::robotSpec(RobotModel::kUr5).max_joint_speed[0];
  char line[160];
  std::snprintf(line, sizeof line, "speedj([%.17g,0,0,0,0,0.2],100,0.4)", limit);
  {
    UrController c(ideal());
    c.submitScript(line);
    c.run(0.2);
    EXPECT_EQ(c.state().safety_mode, sm::kNormal);
    EXPECT_EQ(c.state().qd_actual[0], limit);
  }
  std::snprintf(line, sizeof line, "speedj([%.17g,0,0,0,0,0.2],100,0.4)",
                std::nextafter(limit, 10.0));
  UrController c(ideal());
  c.submitScript(line);
  c.run(0.2);
  EXPECT_EQ(c.state().safety_mode, sm::kProtectiveStop);
  EXPECT_EQ(c.lastStopReason(), StopReason::kJointSpeedLimit);
}

TEST(UrControllerMultiAxis, SpeedJRampsEveryJointInTheTimeOfTheLeadingOne) {
  // speedj([0.3, 0, 0, 0, 0, 3.0], a = 10): the leading joint 6 needs 3.0 / 10 = 0.3 s; joint 1
  // ramps in the same 0.3 s (at 1 rad/s^2), so the joint-space direction is kept.
  ControllerConfig cfg = ideal();
  cfg.q_initial = petmoco::ursim::robotSpec(RobotModel::kUr5).q_home;
  UrController c(cfg);
  c.run(0.04);
  c.submitScript("speedj([0.3,0,0,0,0,3.0],10,5)");
  const double T0 = c.time() + kDt;
  for (int k = 0; k < 60; ++k) {
    c.step();
    const double t = c.time() - T0;
    const double f = t <= 0 ? 0.0 : std::min(1.0, t / 0.3);
    ASSERT_NEAR(c.state().qd_actual[0], 0.3 * f, 1e-9) << "t=" << t;
    ASSERT_NEAR(c.state().qd_actual[5], 3.0 * f, 1e-9) << "t=" << t;
    ASSERT_NEAR(c.state().qd_actual[2], 0.0, 1e-12) << "t=" << t;
  }
}

TEST(UrControllerMultiAxis, JointLimitOnOneJointStopsAllWhileAnotherMoves) {
  // Joint 6 at 3 rad/s from 0 passes +360 deg after about 2.2 s while the base turns at 0.3 rad/s:
  // the position limit of joint 6 stops both.
  ControllerConfig cfg = ideal();
  cfg.q_initial = petmoco::ursim::robotSpec(RobotModel::kUr5).q_home;
  UrController c(cfg);
  const double base0 = c.state().q_actual[0];
  c.submitScript("speedj([0.3,0,0,0,0,3.0],10,5)");
  c.run(3.0);
  EXPECT_EQ(c.state().safety_mode, sm::kProtectiveStop);
  EXPECT_EQ(c.lastStopReason(), StopReason::kJointPositionLimit);
  bool named = false;
  for (const auto& l : c.log()) named = named || l.find("joint 5") != std::string::npos;
  EXPECT_TRUE(named) << "the stop names joint 6 (index 5)";
  const double moved = c.state().q_actual[0] - base0;
  EXPECT_GT(moved, 0.3 * 2.0) << "the base was moving until the stop";
  EXPECT_LT(moved, 0.3 * 2.4);
  EXPECT_GT(c.state().q_actual[5], 2 * 3.14159265358979);
  for (double qd : c.state().qd_actual) EXPECT_NEAR(qd, 0.0, 1e-12);
}

}  // namespace
