// SPDX-License-Identifier: MIT
// The lock-step lab with the UR5 on RTDE at 500 Hz: the host's RtdeClient against ursim's
// RtdeSession (both codecs), the register-driven control program, the same UR5 loop; compared
// with the 125 Hz real-time path on the same plant, input and seed.
#include <gtest/gtest.h>

#include <cmath>

#include "petmoco/cosim/lab.hpp"
#include "petmoco/error.hpp"
#include "petmoco/ur/rtde_protocol.hpp"

namespace petmoco::cosim {
namespace {

constexpr double kPi = 3.14159265358979323846;

/// 10 mm at 0.5 Hz along x and 3 deg at 0.3 Hz in yaw, sampled at 60 Hz.
motion::Trajectory sineHead(double duration_s) {
  motion::Trajectory tr;
  tr.rate_hz = 60.0;
  for (int i = 0; i <= static_cast<int>(duration_s * 60.0) + 1; ++i) {
    motion::TrajectorySample s;
    s.t = i / 60.0;
    const double w = 2 * kPi * 0.5, wr = 2 * kPi * 0.3;
    s.pose[0] = 10.0 * std::sin(w * s.t);
    s.velocity[0] = 10.0 * w * std::cos(w * s.t);
    s.acceleration[0] = -10.0 * w * w * std::sin(w * s.t);
    s.pose[5] = 3.0 * std::sin(wr * s.t);
    s.velocity[5] = 3.0 * wr * std::cos(wr * s.t);
    s.acceleration[5] = -3.0 * wr * wr * std::sin(wr * s.t);
    tr.samples.push_back(s);
  }
  return tr;
}

/// The helmet-ring residual (the plant's truth) after the start-up, and the UR5 cycles seen.
struct Residual : LabObserver {
  double sum_sq = 0.0;
  int n = 0, ur5 = 0, speedl = 0;
  void onEncoder(const EncoderRecord& r) override {
    if (r.t_ns < 2'000'000'000) return;
    sum_sq += r.truth.translation_mm.squaredNorm();
    ++n;
  }
  void onUr5(const Ur5Record& r) override {
    ++ur5;
    if (r.cycle->command.kind == control::RobotCommand::Kind::kSpeedl) ++speedl;
  }
  double rms() const { return std::sqrt(sum_sq / n); }
};

LabConfig config(bool rtde) {
  LabConfig c;
  c.head = sineHead(6.0);
  if (rtde) useRtde(c);
  return c;
}

TEST(LabRtde, TheUr5LoopRunsAt500HzThroughBothCodecsAndTheControlProgram) {
  Residual r;
  Lab lab(config(true));
  lab.run(3.0, &r);
  EXPECT_FALSE(lab.ur5Loop().stopped())
      << control::toString(lab.ur5Loop().safety().firstStop().reason) << " at "
      << lab.ur5Loop().safety().firstStop().t_ns;
  // One loop cycle per RTDE data package, every 2 ms from the UR5's phase (which lies in the
  // first 9 ms): 1500 in 3 s less at most 5.
  EXPECT_GE(lab.stats().ur5_cycles, 1495u);
  EXPECT_LE(lab.stats().ur5_cycles, 1500u);
  EXPECT_EQ(r.speedl, r.ur5);
  const ur::RtdeClient* client = lab.ur5Rtde();
  ASSERT_NE(client, nullptr);
  EXPECT_EQ(client->rtdeStats().data_packages, lab.stats().ur5_cycles);
  EXPECT_EQ(client->rtdeStats().bad_data_packages, 0u);
  EXPECT_EQ(client->rtdeStats().input_packages_sent, lab.stats().ur5_cycles);
  EXPECT_EQ(client->stats().missed_cycles, 0u);
  EXPECT_EQ(client->controllerVersion().major, 5u);
  // The session took every command package; the program ran throughout and acknowledged the
  // commands within the two-cycle pipeline.
  const ursim::RtdeSession* session = lab.ur5RtdeSession();
  ASSERT_NE(session, nullptr);
  EXPECT_EQ(session->stats().input_packages, lab.stats().ur5_cycles);
  EXPECT_EQ(session->stats().bad_input_packages, 0u);
  EXPECT_DOUBLE_EQ(session->outputFrequency(), 500.0);
  EXPECT_TRUE(lab.ur5().controlProgram().running);
  EXPECT_EQ(client->latest().runtime_state, ur::rtde::runtime_state::kPlaying);
  EXPECT_GE(client->acknowledged(), client->nextSequence() - 4);
  EXPECT_EQ(lab.ur5().scriptsRejected(), 0u);
  EXPECT_FALSE(lab.ur5().protectiveStopped());
  EXPECT_EQ(lab.stats().lines_past_horizon, 0u);  // the schedule stays causal at 2 ms
  EXPECT_EQ(lab.stats().read_failures, 0u);
}

// The 500 Hz path removes 12 ms of command-to-motion delay (two cycles: 16 ms at 125 Hz, 4 ms at
// 500 Hz, docs/ur.md) from the same loop: on the same input and seed its residual is smaller, and
// both stay inside the bound of a 100 ms lag (2 sin(w tau / 2) of the motion at 0.5 Hz).
TEST(LabRtde, At500HzTheSameLoopLeavesLessResidualThanAt125Hz) {
  Residual rt, rtde;
  Lab a(config(false));
  a.run(6.0, &rt);
  Lab b(config(true));
  b.run(6.0, &rtde);
  EXPECT_FALSE(a.ur5Loop().stopped());
  EXPECT_FALSE(b.ur5Loop().stopped());
  const double uncompensated = 10.0 / std::sqrt(2.0);
  EXPECT_LT(rt.rms(), 2.0 * std::sin(kPi * 0.5 * 0.1) * uncompensated) << rt.rms();
  EXPECT_LT(rtde.rms(), 2.0 * std::sin(kPi * 0.5 * 0.1) * uncompensated) << rtde.rms();
  EXPECT_LT(rtde.rms(), rt.rms()) << "500 Hz " << rtde.rms() << " mm, 125 Hz " << rt.rms()
                                  << " mm RMS";
  // Four packages per 8 ms packet (the phases differ by less than 8 ms).
  EXPECT_GE(b.stats().ur5_cycles + 4, 4 * a.stats().ur5_cycles);
  EXPECT_LE(b.stats().ur5_cycles, 4 * a.stats().ur5_cycles + 4);
}

// An operator stop reaches the robot as stopl through the registers: the UR5 comes to rest and the
// loop stays stopped.
TEST(LabRtde, AStopReachesTheRobotThroughTheRegisters) {
  Lab lab(config(true));
  lab.run(2.5);
  ASSERT_GT(lab.ur5().state().tcp_speed[0] * lab.ur5().state().tcp_speed[0] +
                lab.ur5().state().tcp_speed[1] * lab.ur5().state().tcp_speed[1],
            1e-8);  // moving with the head
  lab.requestStop();
  lab.run(3.0);
  EXPECT_TRUE(lab.ur5Loop().stopped());
  EXPECT_EQ(lab.ur5Rtde()->lastRegisters().command, ur::rtde::ControlCommand::kStopL);
  for (int i = 0; i < 6; ++i) EXPECT_NEAR(lab.ur5().state().qd_actual[i], 0.0, 1e-9) << i;
}

TEST(LabRtde, ARobotPeriodThatIsNoWholeNumberOfCyclesIsRefused) {
  LabConfig c = config(true);
  c.ur5_robot.period_s = 0.0021;  // 103219.2 cycles
  EXPECT_THROW(Lab lab(c), ConfigError);
}

}  // namespace
}  // namespace petmoco::cosim
