// SPDX-License-Identifier: MIT
// The paper's UR3 head-replay controller: desired twist plus K_p times the error to the predicted
// next pose, every 16.7 ms.
#pragma once

#include "petmoco/control/io.hpp"
#include "petmoco/motion/trajectory.hpp"

namespace petmoco::control {

/// Settings of the head-replay controller.
struct HeadReplayConfig {
  double period_s = 1.0 / 60.0;       ///< Control step (paper: 16.7 ms, the 60 Hz mocap rate).
  double kp_translation_per_s = 5.0;  ///< K_p on the translation error (value not in the paper).
  double kp_rotation_per_s = 5.0;     ///< K_p on the rotation error.
};

/// A desired helmet state in the UR3 base frame (TCP = helmet frame).
struct DesiredState {
  RobotPose pose;                   ///< x_d (m, R).
  Vector6 twist = Vector6::Zero();  ///< x_dot_d [v (m/s); omega (rad/s)], base frame.
};

/// One step's terms (base frame, m and rad).
struct HeadReplayTerms {
  RobotPose predicted;               ///< x_m advanced by x_dot_m over one period.
  Vector6 e_x = Vector6::Zero();     ///< [p_d - p_pred; log(R_d R_pred^T)].
  Vector6 xdot_c = Vector6::Zero();  ///< x_dot_d + K_p e_x (the TCP twist to command).
};

/// x_dot_c = x_dot_d + K_p e_x with e_x the difference between the desired pose of the next step
/// and the predicted pose p_pred = p_m + v_m T, R_pred = exp(omega_m T) R_m (T = period_s).
HeadReplayTerms computeHeadReplay(const DesiredState& desired_next, const Vector6& xdot_d,
                                  const RobotPose& measured, const Vector6& measured_twist,
                                  const HeadReplayConfig& config) noexcept;

/// The desired state of one trajectory sample (x, y, z in mm; roll, pitch, yaw in deg, Euler ZYX;
/// their rates) placed in the UR3 base frame by `T_base_origin` (pose of the trajectory's origin
/// in the base frame, m). Angular velocity from the Euler rates by kin::eulerRateMatrix.
DesiredState desiredFromSample(const motion::TrajectorySample& sample,
                               const RobotPose& T_base_origin) noexcept;

/// Replays a trajectory with computeHeadReplay: step(k) targets sample k+1 with the feed-forward
/// of sample k (the last sample holds its pose with zero feed-forward).
class HeadReplayController {
 public:
  /// @throws petmoco::ConfigError if the trajectory is empty or its rate is not positive.
  HeadReplayController(const motion::Trajectory& trajectory, const RobotPose& T_base_origin,
                       HeadReplayConfig config);
  /// The command for step k from the measured UR3 state. Never throws; k past the end holds the
  /// last pose.
  HeadReplayTerms step(std::size_t k, const RobotPose& measured,
                       const Vector6& measured_twist) const noexcept;
  /// x_d and x_dot_d of sample k (the last sample past the end) in the UR3 base frame.
  DesiredState desired(std::size_t k) const noexcept;
  std::size_t size() const noexcept { return trajectory_.samples.size(); }
  const HeadReplayConfig& config() const noexcept { return config_; }

 private:
  motion::Trajectory trajectory_;
  RobotPose T_base_origin_;
  HeadReplayConfig config_;
};

}  // namespace petmoco::control
