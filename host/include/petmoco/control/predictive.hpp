// SPDX-License-Identifier: MIT
// Predictive compensation: a Smith-predictor-style controller for the UR5 ring. A model of the
// robot's speedl response (dead time, speedl ramp, servo lag) predicts where the commands already
// sent will take the ring; the head is extrapolated from the estimated relative velocity and
// acceleration; the command is chosen for the time it will act. Every prediction is bounded.
#pragma once

#include <cstdint>

#include "petmoco/control/compensation.hpp"
#include "petmoco/control/io.hpp"

namespace petmoco::control {

/// The UR controller's response to speedl as docs/ur.md describes the simulator and the paper's
/// ramp test measured it: a command sent after the packet of time t_k acts from t_k + period
/// (the next cycle start) plus command_latency_s, the commanded twist ramps linearly to it at the
/// speedl acceleration, and the TCP follows the commanded twist through a first-order lag.
struct RobotResponseModel {
  double period_s = 0.008;               ///< 125 Hz (CB3); 0.002 for e-Series / RTDE at 500 Hz.
  double command_latency_s = 0.0;        ///< Extra command-to-motion latency.
  double servo_time_constant_s = 0.004;  ///< The servo's first-order lag.
};

/// Settings of the predictive compensator.
struct PredictiveConfig {
  RobotResponseModel robot;
  /// Gains (1/s) on the predicted pose difference. Higher than eq. 1's K_p: with the delay
  /// predicted out, the loop stays stable (docs/control.md, "Predictive compensation").
  double kp_translation_per_s = 15.0;
  double kp_rotation_per_s = 10.0;
  /// speedl acceleration the commands are sent with (the model ramps at it).
  double speedl_acceleration_m_s2 = 5.0;
  /// Bounds of the head prediction: head speed (the paper's data: <= 0.35 m/s, 70 deg/s, with
  /// margin), head acceleration, and the horizon.
  double max_head_speed_m_s = 0.5;
  double max_head_rot_speed_rad_s = 2.0;
  double max_head_accel_m_s2 = 10.0;
  double max_head_rot_accel_rad_s2 = 50.0;
  double max_horizon_s = 0.05;
  /// Use the estimated relative acceleration (EncoderInterface's e_x_ddot) in the head's
  /// extrapolation; false: constant velocity.
  bool use_acceleration = true;
  /// The ring frame {R} in the TCP frame (as CompensationConfig).
  Eigen::Vector3d p_tcp_ring_m = Eigen::Vector3d::Zero();
  Eigen::Matrix3d R_tcp_ring = Eigen::Matrix3d::Identity();
};

/// One cycle's decision with everything the safety checks and the logs need.
struct PredictiveTerms {
  /// The same fields as equation 1's terms where they mean the same (e_x, e_xdot, x_dot_m in the
  /// base frame; xdot_d = the predicted head twist at the effect time; xdot_c = the command).
  CompensationTerms terms;
  double horizon_s = 0.0;  ///< From the measurement to the time the command acts.
  /// The pose difference predicted at the effect time (base frame, m and rad), with the command.
  Vector6 e_predicted = Vector6::Zero();
  /// The same as a helmet pose in the ring frame (mm), for the clearance check.
  kin::Pose T_ring_helmet_predicted;
  /// A bound clipped the head prediction this cycle.
  bool bounded = false;
};

/// The controller. One instance per loop; step() each robot packet, then commandSent() with the
/// twist that actually went out (after the safety limits). Allocation-free, never throws;
/// non-finite inputs give non-finite outputs, which the command check turns into a stop.
class PredictiveCompensator {
 public:
  explicit PredictiveCompensator(const PredictiveConfig& config = {}) noexcept;

  /// The command for the packet at now_ns (robot state at now_ns, measurement m of m.t_ns).
  const PredictiveTerms& step(const HeadMeasurement& m, const RobotState& robot,
                              std::int64_t now_ns) noexcept;
  /// The TCP twist sent this cycle (what the robot will execute); a stop sends zero.
  void commandSent(const Vector6& tcp_twist) noexcept;
  /// Forget the command history (the robot is at rest).
  void reset() noexcept;

  const PredictiveConfig& config() const noexcept { return config_; }
  const PredictiveTerms& last() const noexcept { return terms_; }

 private:
  /// Ring twist (ring origin, base frame) displacement from now over `horizon` under the pending
  /// command and `next` (the command being chosen), by the response model.
  Vector6 ringDisplacement(const Vector6& v_actual, const Vector6& v_target, const Vector6& next,
                           std::int64_t next_start_ns, double horizon_s) const noexcept;
  /// When a command sent at t_ns starts to act (the next cycle start after t + latency).
  std::int64_t applicationTime(std::int64_t sent_ns) const noexcept;

  /// Sent commands (ring twist, base frame) with their send times, newest last.
  struct Sent {
    std::int64_t t_ns = 0;
    std::int64_t applies_ns = 0;  ///< applicationTime(t_ns)
    Vector6 twist = Vector6::Zero();
  };
  static constexpr int kHistory = 16;

  /// The command in effect at time t_ns (the newest whose application has started); `fallback`
  /// (the robot's current target twist) when none in the history has started yet.
  const Vector6& commandAt(std::int64_t t_ns, const Vector6& fallback) const noexcept;

  PredictiveConfig config_;
  Sent sent_[kHistory];
  int sent_count_ = 0;
  int sent_head_ = 0;  ///< index of the oldest
  std::int64_t now_ns_ = 0;
  Eigen::Vector3d lever_m_ = Eigen::Vector3d::Zero();  ///< R_base_tcp p_tcp_ring at the last step
  PredictiveTerms terms_;
};

}  // namespace petmoco::control
