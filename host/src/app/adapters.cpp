// SPDX-License-Identifier: MIT
// Board -> MeasurementSource and UR connection -> RobotIo.
#include "petmoco/app/adapters.hpp"

#include <chrono>

#include "petmoco/ur/rtde_protocol.hpp"

namespace petmoco::app {

using control::EncoderSample;
using control::RobotCommand;
using control::RobotState;

filter::EdgeTiming edgeTimingOf(const board::ChannelFeedback& ch, double tick_s) noexcept {
  const board::EncoderVelocity& v = ch.velocity;
  filter::EdgeTiming t;
  t.timing = true;
  t.tick_s = tick_s;
  // docs/registers.md: each quarter holds its cycles - 1, so the last full cycle lasted PERIOD + 4
  // ticks and a quarter Q + 1; an edge reaches the counters kEdgeFilterDelayTicks after it
  // happened (half a tick of sampling included).
  t.cycle_s = (static_cast<double>(v.period_ticks) + 4.0) * tick_s;
  t.qtr1_s = (static_cast<double>(v.qtr1_ticks) + 1.0) * tick_s;
  t.qtr5_s = (static_cast<double>(v.qtr5_ticks) + 1.0) * tick_s;
  t.since_edge_s = (static_cast<double>(v.run_ticks) + kEdgeFilterDelayTicks) * tick_s;
  t.positive = v.positive;
  t.last_edge_up = v.run_positive;
  t.cycle_valid = !v.overflow && !v.dir_change && !v.error && !v.partial && v.period_ticks > 0 &&
                  v.qtr5_positive == v.positive;
  t.acceleration_valid = t.cycle_valid && !v.qtr1_overflow && !v.qtr5_overflow &&
                         v.qtr1_mask == v.qtr5_mask && v.qtr1_positive == v.positive;
  t.at_rest = v.run_overflow;
  return t;
}

bool BoardMeasurementSource::read(EncoderSample& out) noexcept {
  if (board_->readFeedback(feedback_) != board::ReadStatus::kOk || !feedback_.valid) return false;
  out.t_ns = clock_->nowNs();
  for (int i = 0; i < kin::kNumStrings; ++i) {
    const board::ChannelFeedback& ch = feedback_.channel[static_cast<std::size_t>(i)];
    out.counts[static_cast<std::size_t>(i)] = ch.count;
    out.count_rates_cps[i] = ch.velocity.velocity_cps;
    out.count_accel_cps2[i] = ch.velocity.acceleration_cps2;
    out.predicted_rates_cps[i] = ch.velocity.predicted_cps;
    out.timing[static_cast<std::size_t>(i)] = edgeTimingOf(ch, board::kSysclkPeriodS);
    out.count_run_s[i] = ch.velocity.run_s;
  }
  out.board_time_s = feedback_.time_s;
  out.rates_valid = true;
  out.timing_valid = true;
  return true;
}

void UrRobotIo::convert(const ur::RobotState& in, RobotState& out) noexcept {
  out.tcp.p_m = Eigen::Vector3d(in.tcp_pose[0], in.tcp_pose[1], in.tcp_pose[2]);
  out.tcp.rotation = kin::expSo3(Eigen::Vector3d(in.tcp_pose[3], in.tcp_pose[4], in.tcp_pose[5]));
  for (int i = 0; i < 6; ++i) {
    out.tcp_twist[i] = in.tcp_speed[static_cast<std::size_t>(i)];
    out.tcp_twist_target[i] = in.tcp_speed_target[static_cast<std::size_t>(i)];
  }
  out.has_target = in.has_tcp_target;
  const bool running = !in.has_robot_mode || in.robot_mode == ur::robot_mode::kRunning;
  const bool normal = !in.has_safety_mode || in.safety_mode == ur::safety_mode::kNormal;
  // RTDE: the control program must be playing (runtime_state 2) for the registers to move it.
  const bool playing =
      !in.has_runtime_state || in.runtime_state == ur::rtde::runtime_state::kPlaying;
  out.ready = running && normal && playing;
  out.controller_time_s = in.time_s;
}

bool UrRobotIo::waitForState(RobotState& out, std::int64_t timeout_ns) noexcept {
  if (!connection_->waitForState(std::chrono::microseconds(timeout_ns / 1000))) return false;
  if (!connection_->hasState()) return false;
  convert(connection_->latest(), out);
  out.t_ns = clock_->nowNs();
  out.sequence = connection_->stats().packets;
  return true;
}

bool UrRobotIo::send(const RobotCommand& c) noexcept {
  switch (c.kind) {
    case RobotCommand::Kind::kSpeedl: {
      ur::SpeedL s;
      for (int i = 0; i < 6; ++i) s.twist[static_cast<std::size_t>(i)] = c.twist[i];
      s.acceleration = c.acceleration_m_s2;
      s.time_s = c.time_s;
      return connection_->send(ur::Command{s});
    }
    case RobotCommand::Kind::kStop: {
      ur::StopL s;
      s.deceleration = c.acceleration_m_s2;
      return connection_->send(ur::Command{s});
    }
    case RobotCommand::Kind::kNone:
      break;
  }
  return true;
}

}  // namespace petmoco::app
