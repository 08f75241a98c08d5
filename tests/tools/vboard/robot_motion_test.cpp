// SPDX-License-Identifier: MIT
// The virtual board's robot motion (tools/vboard/robot_motion.hpp) from a simulated UR's packets,
// in simulated time: the UR3 replays a head-like motion with speedl at 60 Hz and 10 m/s^2 (as
// petmoco-replay drives it), its 125 Hz packets arrive with a jitter of up to 1.5 ms, and the
// board asks for the pose every 1 ms as its knots need it. The knots' motion must be the robot's:
// no faster change of speed than the robot itself can make. A knot extrapolated past the newest
// packet and then overtaken by the next packet jumps by the speed change it missed; the board's
// edge-timing velocity then disagrees with its counts (the virtual lab's count-rate stops).
#include "robot_motion.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <random>
#include <string>
#include <vector>

#include "petmoco/app/adapters.hpp"
#include "petmoco/board/encoder_velocity.hpp"
#include "petmoco/control/plausibility.hpp"
#include "petmoco/model/enc_channel.hpp"
#include "petmoco/plant/string_lines.hpp"
#include "petmoco/ursim/controller.hpp"
#include "robot_lines.hpp"

namespace petmoco::test {
namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kSpeedlA = 10.0;  // m/s^2, the replay's speedl acceleration

/// The largest |d^2 p / dt^2| (m/s^2) of the knots' TCP positions over `seconds` of the motion,
/// and how many knots were past the newest packet.
struct KnotRun {
  double max_accel = 0.0;
  int extrapolated = 0;
  double max_lag = 0.0;            ///< the shown instant's largest lag behind the nominal one (s)
  double max_past = 0.0;           ///< the furthest a knot lay past the newest packet (s)
  std::vector<Eigen::Vector3d> p;  ///< the knots' TCP positions (m), 1 ms apart
  std::vector<Eigen::Vector3d> v;  ///< and velocities (m/s)
};

/// `late_every`: every n-th packet (0: none) is held 30 ms, and the ones behind it with it (one
/// TCP stream), as on a loaded machine.
/// `warp`: the shown instant slows down before the newest packet (ShownTime), as the virtual board
/// does; without it the knots run past it.
KnotRun run(double delay_s, int late_every = 0, bool warp = true, double seconds = 1.2) {
  ursim::ControllerConfig cfg;
  cfg.robot = ursim::RobotModel::kUr3;
  ursim::UrController robot(cfg);
  robot.run(0.04);
  vboard::RobotMotion motion(delay_s);
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> jitter(0.0, 1.5e-3);
  struct Packet {
    double arrival_s, time_s;
    Eigen::Isometry3d T;
    kin::Vector6 twist;
  };
  std::vector<Packet> packets;
  auto record = [&] {
    control::RobotState s;
    app::UrRobotIo::convert(robot.state(), s);
    Packet p;
    p.time_s = robot.time();
    p.arrival_s = robot.time() + 0.2e-3 + jitter(rng);  // wall = controller time + latency
    const int n = static_cast<int>(packets.size());
    if (late_every > 0 && n > 0 && n % late_every == 0) p.arrival_s += 0.030;
    if (!packets.empty()) p.arrival_s = std::max(p.arrival_s, packets.back().arrival_s);
    p.T.setIdentity();
    p.T.linear() = s.tcp.rotation;
    p.T.translation() = s.tcp.p_m;
    p.twist = s.tcp_twist;
    packets.push_back(p);
  };
  record();
  // 60 Hz speedl targets of a 1.5 Hz sway (0.25 m/s in x, 0.15 m/s in z), each ramped at 10 m/s^2.
  const double t_start = robot.time();
  double next_command = t_start;
  while (robot.time() < t_start + seconds + 0.1) {
    if (robot.time() >= next_command - 1e-9) {
      const double u = robot.time() - t_start;
      const double vx = 0.25 * std::sin(2.0 * kPi * 1.5 * u);
      const double vz = 0.15 * std::sin(2.0 * kPi * 1.5 * u + 1.0);
      robot.submitScript("speedl([" + std::to_string(vx) + ",0," + std::to_string(vz) + ",0,0,0]," +
                         std::to_string(kSpeedlA) + ",0.1)");
      next_command += 1.0 / 60.0;
    }
    robot.step();
    record();
  }
  // The board's knots, 1 ms apart in wall time, each after the packets that arrived by then.
  KnotRun out;
  vboard::ShownTime shown(vboard::RobotLines::kLeadS);
  std::vector<Eigen::Vector3d> p;
  std::size_t delivered = 0;
  const double w0 = packets.front().arrival_s;
  for (int k = 0; k < static_cast<int>(seconds * 1e3); ++k) {
    const double w = w0 + 1e-3 * k;
    while (delivered < packets.size() && packets[delivered].arrival_s <= w) {
      const Packet& q = packets[delivered++];
      motion.add(q.arrival_s, q.time_s, q.T, q.twist);
    }
    motion.advance(w);
    const double lag = warp ? shown.step(1e-3, motion.reach(w, shown.lag())) : 0.0;
    if (motion.reach(w, lag) < 0.0) ++out.extrapolated;
    out.max_past = std::max(out.max_past, -motion.reach(w, lag));
    out.max_lag = std::max(out.max_lag, lag);
    Eigen::Isometry3d T;
    kin::Vector6 tw;
    motion.at(w, lag, T, tw);
    tw *= warp ? shown.rate() : 1.0;  // per second of board time
    p.push_back(T.translation());
    out.v.push_back(tw.head<3>());
  }
  for (std::size_t k = 1; k + 1 < p.size(); ++k) {
    const double a = (p[k + 1] - 2.0 * p[k] + p[k - 1]).norm() / 1e-6;
    out.max_accel = std::max(out.max_accel, a);
  }
  out.p = p;
  return out;
}

/// The robot's largest acceleration: each 8 ms cycle the speedl ramp steps the target's speed by
/// a T (the target moves at the cycle's mean rate), and the servo's first-order lag follows a
/// step at (a T) / tau at first, then less.
double robotMaxAccel() {
  const ursim::ControllerConfig c;
  return kSpeedlA * c.period_s / c.servo_time_constant_s;
}

TEST(VboardRobotMotion, InterpolatedKnotsChangeSpeedNoFasterThanTheRobot) {
  // One packet period behind the packets, the knots lie between two packets (the Hermite curve
  // through both): their speed changes no faster than the robot's own. The virtual board does
  // not add this latency (kDelayS = 0); this checks RobotMotion's interpolation.
  const KnotRun r = run(0.008);
  std::printf(
      "knots 8 ms behind: max acceleration %.2f m/s^2 (the robot's bound %.1f), %d past "
      "the newest packet by at most %.1f ms\n",
      r.max_accel, robotMaxAccel(), r.extrapolated, 1e3 * r.max_past);
  EXPECT_LE(r.max_accel, robotMaxAccel());
  EXPECT_LE(r.max_past, 1.7e-3);  // no more than the packets' jitter
}

TEST(VboardRobotMotion, OnTimePacketsLeaveTheShownInstantOnTime) {
  // The virtual board's setting: the knots at the packets' instant, extrapolated from the newest
  // packet for up to one period plus the jitter, and the shown instant never slowed.
  const KnotRun r = run(vboard::RobotLines::kDelayS);
  std::printf(
      "knots at the packets' instant: %d past the newest packet by at most %.1f ms, lag "
      "%.1f ms, max acceleration %.0f m/s^2\n",
      r.extrapolated, 1e3 * r.max_past, 1e3 * r.max_lag, r.max_accel);
  EXPECT_LE(r.max_past, 0.008 + 1.7e-3);
  EXPECT_LT(r.max_lag, 1.7e-3);  // a jitter past kLeadS - kBrakeS slows it by no more than that
}

TEST(VboardRobotMotion, LatePacketsSlowTheShownInstantInsteadOfMovingTheStrings) {
  // Every 20th packet 30 ms late (a loaded machine): the shown instant slows down before it runs
  // kLeadS past the newest packet, and catches up afterwards; knots that ran on would be moved
  // by up to 0.5 a (30 ms)^2 when the late packet arrives.
  const KnotRun r = run(vboard::RobotLines::kDelayS, 20);
  const KnotRun jumping = run(vboard::RobotLines::kDelayS, 20, false);
  std::printf(
      "30 ms late packets: knots at most %.1f ms past the newest packet (%.1f if they ran "
      "on), max acceleration %.0f m/s^2 (%.0f), lag up to %.1f ms\n",
      1e3 * r.max_past, 1e3 * jumping.max_past, r.max_accel, jumping.max_accel, 1e3 * r.max_lag);
  // The rate falls at kRateSlew: from 1 to 0 it covers 0.5 / kRateSlew of controller time.
  EXPECT_LE(r.max_past, vboard::RobotLines::kLeadS + 0.5 / vboard::ShownTime::kRateSlew);
  EXPECT_GT(jumping.max_past, 0.030);
  EXPECT_LT(r.max_accel, 0.25 * jumping.max_accel);
  EXPECT_GT(r.max_lag, 0.015);  // it did slow down
  EXPECT_LT(r.max_lag, 0.035);
}

/// The count-rate check (CountRateMonitor, defaults) on what the firmware reports for a string
/// from a fixed anchor 120 mm away to the knots' TCP: the knots through plant::StringLines (cubic
/// Hermite between 1 ms knots, as the virtual board plays them) into the firmware model's encoder
/// channel, cycle by cycle, read at 1 kHz and decoded as the host does. Returns the first fault
/// (kNone if none) and the largest mismatch above the limit's relative part (counts).
struct FirmwareRun {
  control::MeasurementFault fault;
  double needed_counts = 0.0;
};

FirmwareRun throughTheFirmware(const KnotRun& knots) {
  constexpr std::uint64_t kCyclesPerMs = 49152;
  const Eigen::Vector3d anchor =
      knots.p.front() - 0.12 * Eigen::Vector3d(1.0, 0.0, 1.0).normalized();
  auto knot = [&](std::size_t k, plant::ChannelValues& l, plant::ChannelValues& r) {
    const Eigen::Vector3d d = knots.p[k] - anchor;
    l.fill(100.0);
    r.fill(0.0);
    l[0] = 1e3 * d.norm();
    r[0] = 1e3 * d.dot(knots.v[k]) / d.norm();
  };
  plant::StringLines lines(std::array<plant::StringEncoderConfig, plant::kNumChannels>{});
  plant::ChannelValues l{}, r{};
  knot(0, l, r);
  lines.start(l, r);
  model::EncChannel channel;
  control::CountRateMonitor monitor;
  control::CountRateConfig zero;
  zero.tolerance_counts = 0.0;
  control::CountRateMonitor measure(zero);
  FirmwareRun out;
  std::uint64_t cycle = 0;
  for (std::size_t k = 1; k < knots.p.size(); ++k) {
    knot(k, l, r);
    lines.extendTo(k * kCyclesPerMs, l, r);
    for (; cycle < k * kCyclesPerMs; ++cycle) {
      const plant::Lines x = lines.linesAt(cycle);
      channel.step({false, (x.a & 1u) != 0, (x.b & 1u) != 0, (x.index & 1u) != 0});
    }
    const board::EncoderVelocity v = board::decodeEncoderVelocity(channel.period(), channel.qtr1(),
                                                                  channel.qtr5(), channel.run());
    control::EncoderSample s;
    s.t_ns = static_cast<std::int64_t>(k) * 1'000'000;
    s.board_time_s = static_cast<double>(k) * 1e-3;
    const auto count = static_cast<std::int32_t>(channel.encData() & 0xFFFFFFu) - 0x800000;
    for (int i = 0; i < 6; ++i) {
      s.counts[static_cast<std::size_t>(i)] = count;
      s.count_rates_cps[i] = v.velocity_cps;
      s.count_run_s[i] = v.run_s;
    }
    s.rates_valid = true;
    const control::MeasurementFault f = monitor.update(s);
    if (f.reason != control::SafetyReason::kNone &&
        out.fault.reason == control::SafetyReason::kNone) {
      out.fault = f;
    }
    const control::MeasurementFault m = measure.update(s);
    if (m.reason != control::SafetyReason::kNone) {
      out.needed_counts = std::max(out.needed_counts, m.value - m.limit);
    }
  }
  return out;
}

TEST(VboardRobotMotion, TheFirmwaresVelocityAgreesWithItsCountsOnTheKnots) {
  // The virtual lab's count-rate stops ("encoder velocity disagrees with counts", 52 against 37
  // counts 0.37 s in, as the UR3 sped up into the replay, on a loaded machine) came from knots
  // past a late packet, moved when it arrived. Every 20th packet 30 ms late: with the shown
  // instant slowing down the firmware model stays within the check's tolerance; with knots
  // running past the newest packet it does not.
  const FirmwareRun slowed = throughTheFirmware(run(vboard::RobotLines::kDelayS, 20, true, 0.6));
  const FirmwareRun jumping = throughTheFirmware(run(vboard::RobotLines::kDelayS, 20, false, 0.6));
  std::printf(
      "count-rate check on the knots through the firmware model, 30 ms late packets: "
      "%.1f counts needed (%.1f if the knots ran past the newest packet; tolerance %.0f)\n",
      slowed.needed_counts, jumping.needed_counts, control::CountRateConfig{}.tolerance_counts);
  EXPECT_EQ(slowed.fault.reason, control::SafetyReason::kNone)
      << "mismatch " << slowed.fault.value << " counts, limit " << slowed.fault.limit;
  EXPECT_LT(slowed.needed_counts, control::CountRateConfig{}.tolerance_counts);
  EXPECT_EQ(jumping.fault.reason, control::SafetyReason::kCountRateMismatch);
}

}  // namespace
}  // namespace petmoco::test
