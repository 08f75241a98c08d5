// SPDX-License-Identifier: MIT
// The paper's UR5 compensation controller (equation 1 with the exponential gains K_e^T, K_e^R).
#pragma once

#include "petmoco/control/io.hpp"

namespace petmoco::control {

/// The paper's exponential gain K_e(delta) = (delta/delta_max) exp(delta/delta_max - 1) for
/// 0 <= delta < delta_max and 1 for delta >= delta_max. Continuous at delta_max (both sides 1).
/// Negative or non-finite delta gives 0; a non-positive delta_max gives 1 (full feed-forward).
double exponentialGain(double delta, double delta_max) noexcept;

/// Settings of the compensation controller. Defaults are the paper's where it gives them.
struct CompensationConfig {
  /// K_p (1/s) on the translational part of e_x. The paper states a constant gain without its
  /// value; 10/s is our choice (docs/control.md: simulated residuals for 1 to 20/s).
  double kp_translation_per_s = 10.0;
  /// K_p (1/s) on the rotational part of e_x (equal to the translational one: a scalar K_p).
  double kp_rotation_per_s = 10.0;
  double delta_t_max_mm = 20.0;   ///< delta^T_max (paper: 20 mm).
  double delta_r_max_deg = 14.0;  ///< delta^R_max (paper: 14 deg).
  /// The ring frame {R} in the TCP frame (ring mount on the flange). Identity when the robot's
  /// TCP is set to the ring frame, which is what the paper's x_dot_m assumes.
  Eigen::Vector3d p_tcp_ring_m = Eigen::Vector3d::Zero();
  Eigen::Matrix3d R_tcp_ring = Eigen::Matrix3d::Identity();
};

/// Every intermediate of equation 1 for one cycle (logged by the 125 Hz loop).
/// All six-vectors are [translation; rotation] in the robot base frame, in m, m/s, rad, rad/s.
struct CompensationTerms {
  Vector6 e_x = Vector6::Zero();        ///< Pose difference (helmet relative to ring).
  Vector6 e_xdot = Vector6::Zero();     ///< Velocity difference.
  Vector6 xdot_m = Vector6::Zero();     ///< Measured twist of the ring frame origin.
  Vector6 xdot_d = Vector6::Zero();     ///< Desired feed-forward x_dot_m + e_xdot.
  double delta_t_mm = 0.0;              ///< delta^T = |translation of e_x|.
  double delta_r_deg = 0.0;             ///< delta^R = axis-angle angle of e_x.
  double k_e_t = 0.0;                   ///< K_e^T(delta^T).
  double k_e_r = 0.0;                   ///< K_e^R(delta^R).
  Vector6 xdot_c = Vector6::Zero();     ///< Commanded twist of the ring frame origin (eq. 1).
  Vector6 tcp_twist = Vector6::Zero();  ///< The same motion as a TCP twist (what speedl takes).
};

/// Equation 1: x_dot_c = K_p e_x + diag(K_e^T I3, K_e^R I3) (x_dot_m + e_x_dot).
///
/// `e_x` = [t (mm); rotation vector (rad)] and `e_xdot` = [v (mm/s); omega (rad/s)] are the
/// filtered measurements in the ring frame (HeadMeasurement). They are rotated into the base frame
/// with R_base_ring = R_base_tcp R_tcp_ring. x_dot_m is the ring origin's twist from the robot's
/// TCP twist (v_ring = v_tcp + omega x r, r = R_base_tcp p_tcp_ring); the commanded ring twist is
/// turned back into a TCP twist the same way. Allocation-free, never throws; non-finite inputs give
/// non-finite outputs, which the safety check rejects.
CompensationTerms computeCompensation(const Vector6& e_x, const Vector6& e_xdot,
                                      const RobotState& robot,
                                      const CompensationConfig& config) noexcept;

}  // namespace petmoco::control
