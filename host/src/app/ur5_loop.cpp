// SPDX-License-Identifier: MIT
// The 125 Hz UR5 loop: safety checks, equation 1, command limits, speedl or stop.
#include "petmoco/app/ur5_loop.hpp"

#include <cmath>
#include <limits>

namespace petmoco::app {
namespace {

constexpr double kSPerNs = 1e-9;
constexpr double kMsPerNs = 1e-6;

}  // namespace

using control::RobotCommand;
using control::SafetyReason;

namespace {
control::PredictiveConfig predictiveOf(const Ur5LoopConfig& c) noexcept {
  control::PredictiveConfig p = c.predictive;
  p.speedl_acceleration_m_s2 = c.speedl_acceleration_m_s2;
  p.robot.period_s = c.nominal_period_s;
  p.p_tcp_ring_m = c.compensation.p_tcp_ring_m;
  p.R_tcp_ring = c.compensation.R_tcp_ring;
  return p;
}
}  // namespace

Ur5Loop::Ur5Loop(const Ur5LoopConfig& config) noexcept
    : config_(config),
      safety_(config.safety),
      predictor_(predictiveOf(config)),
      plausibility_(config.plausibility) {}

bool Ur5Loop::operatorClear(std::int64_t now_ns) noexcept {
  if (!safety_.clear(now_ns)) return false;
  plausibility_.reset();
  predictor_.reset();
  previous_command_ = RobotCommand{};
  previous_t_ns_ = -1;
  have_robot_time_ = false;
  return true;
}

void Ur5Loop::requestStop(std::int64_t now_ns) noexcept {
  safety_.report(control::SafetyEvent{now_ns, SafetyReason::kOperatorStop, 0.0, 0.0});
}

void Ur5Loop::reportStop(const control::SafetyEvent& event) noexcept { safety_.report(event); }

const Ur5Cycle& Ur5Loop::step(const control::RobotState& robot,
                              const control::HeadMeasurement* measurement,
                              std::int64_t now_ns) noexcept {
  Ur5Cycle& c = cycle_;
  c.t_ns = now_ns;
  c.robot_sequence = robot.sequence;
  c.measurement_sequence = measurement ? measurement->sequence : 0;
  c.measurement_age_ns = measurement ? now_ns - measurement->t_ns : 0;
  c.reason = SafetyReason::kNone;
  c.terms = control::CompensationTerms{};

  const double dt_s = previous_t_ns_ >= 0 && now_ns > previous_t_ns_
                          ? static_cast<double>(now_ns - previous_t_ns_) * kSPerNs
                          : config_.nominal_period_s;
  const std::int64_t stale_ns = config_.safety.max_measurement_age_ns;
  SafetyReason reason = SafetyReason::kNone;
  // A stall of this loop (the process was stopped, starved or swapped): whatever it missed,
  // it must not resume as if nothing happened.
  if (previous_t_ns_ >= 0 && now_ns - previous_t_ns_ > stale_ns && !safety_.stopped()) {
    safety_.report(control::SafetyEvent{now_ns, SafetyReason::kLoopStall,
                                        static_cast<double>(now_ns - previous_t_ns_) * kMsPerNs,
                                        static_cast<double>(stale_ns) * kMsPerNs});
    reason = SafetyReason::kLoopStall;
  }
  previous_t_ns_ = now_ns;
  // The robot's own clock: packets between the previous cycle's state and this one's.
  c.robot_missed = 0;
  if (std::isfinite(robot.controller_time_s)) {
    if (have_robot_time_) {
      const double step_s = robot.controller_time_s - previous_robot_time_s_;
      const double periods = std::round(step_s / config_.nominal_period_s);
      if (periods > 1.0 && periods < 1e9) {
        c.robot_missed = static_cast<std::uint64_t>(periods) - 1;
        missed_packets_ += c.robot_missed;
      }
      if (step_s * 1e9 > static_cast<double>(stale_ns) && !safety_.stopped()) {
        safety_.report(control::SafetyEvent{now_ns, SafetyReason::kRobotTimeJump, step_s * 1e3,
                                            static_cast<double>(stale_ns) * kMsPerNs});
        reason = SafetyReason::kRobotTimeJump;
      }
    }
    previous_robot_time_s_ = robot.controller_time_s;
    have_robot_time_ = true;
  }

  if (!safety_.stopped()) reason = safety_.checkRobot(robot, now_ns);
  if (!safety_.stopped()) reason = safety_.checkMeasurement(measurement, now_ns, c.clearance_mm);
  c.predicted_clearance_mm = std::numeric_limits<double>::quiet_NaN();
  c.horizon_s = 0.0;
  const bool predictive = config_.controller == Ur5Controller::kPredictive;
  if (!safety_.stopped()) {
    if (predictive) {
      const control::PredictiveTerms& p = predictor_.step(*measurement, robot, now_ns);
      c.terms = p.terms;
      c.horizon_s = p.horizon_s;
      // The safety checks see the prediction as well as the measurement.
      predicted_ = *measurement;
      predicted_.T_ring_helmet = p.T_ring_helmet_predicted;
      predicted_.e_x.head<3>() = p.T_ring_helmet_predicted.translation_mm;
      predicted_.e_x.tail<3>() = kin::logSo3(p.T_ring_helmet_predicted.rotation);
      reason = safety_.checkMeasurement(&predicted_, now_ns, c.predicted_clearance_mm);
    } else {
      c.terms = control::computeCompensation(measurement->e_x, measurement->e_xdot, robot,
                                             config_.compensation);
    }
  }
  if (!safety_.stopped()) {
    const control::MeasurementFault f =
        plausibility_.check(*measurement, robot, c.terms, previous_command_);
    if (f.reason != SafetyReason::kNone) {
      safety_.report(control::SafetyEvent{now_ns, f.reason, f.value, f.limit});
      reason = f.reason;
    }
  }
  if (!safety_.stopped()) {
    kin::Vector6 twist = c.terms.tcp_twist;
    reason = safety_.limitCommand(twist, dt_s, now_ns);
    if (!safety_.stopped()) {
      c.command.kind = RobotCommand::Kind::kSpeedl;
      c.command.twist = twist;
      c.command.acceleration_m_s2 = config_.speedl_acceleration_m_s2;
      c.command.time_s = config_.speedl_time_s;
      if (predictive) predictor_.commandSent(twist);
      previous_command_ = c.command;
      return c;
    }
  }
  if (predictive) predictor_.commandSent(kin::Vector6::Zero());
  c.reason = reason != SafetyReason::kNone ? reason : safety_.firstStop().reason;
  c.command.kind = RobotCommand::Kind::kStop;
  c.command.twist.setZero();
  c.command.acceleration_m_s2 = config_.stop_acceleration_m_s2;
  c.command.time_s = 0.0;
  previous_command_ = c.command;
  return c;
}

bool Ur5Loop::runOnce(control::RobotIo& robot,
                      rt::LatestValue<control::HeadMeasurement>& measurements, rt::Clock& clock,
                      std::int64_t timeout_ns) noexcept {
  if (!robot.waitForState(robot_, timeout_ns)) {
    const std::int64_t now = clock.nowNs();
    safety_.report(control::SafetyEvent{now, SafetyReason::kRobotStateStale,
                                        static_cast<double>(timeout_ns) * 1e-6,
                                        static_cast<double>(timeout_ns) * 1e-6});
    // This cycle is a stop row of its own (time, reason, the stop command), not a copy of the
    // last speedl.
    Ur5Cycle& c = cycle_;
    c.t_ns = now;
    c.measurement_age_ns = have_measurement_ ? now - measurement_.t_ns : 0;
    c.terms = control::CompensationTerms{};
    c.robot_missed = 0;
    c.reason = SafetyReason::kRobotStateStale;
    c.command = RobotCommand{};
    c.command.kind = RobotCommand::Kind::kStop;
    c.command.acceleration_m_s2 = config_.stop_acceleration_m_s2;
    previous_command_ = c.command;
    previous_t_ns_ = now;
    robot.send(c.command);
    return false;
  }
  const std::int64_t now = clock.nowNs();
  if (measurements.readLatest(measurement_)) have_measurement_ = true;
  const Ur5Cycle& c = step(robot_, have_measurement_ ? &measurement_ : nullptr, now);
  if (!robot.send(c.command)) {
    safety_.report(control::SafetyEvent{now, SafetyReason::kSendFailed, 0.0, 0.0});
    return false;
  }
  return true;
}

}  // namespace petmoco::app
