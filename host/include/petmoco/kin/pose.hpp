// SPDX-License-Identifier: MIT
// Rigid-body pose value type, Euler ZYX helpers and the SO(3) exponential/logarithm maps.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>

namespace petmoco::kin {

/// Six-vector: string lengths (mm), string rates (mm/s) or a twist [v (mm/s); omega (rad/s)].
using Vector6 = Eigen::Matrix<double, 6, 1>;
/// 6x6 matrix (the velocity Jacobian and its relatives).
using Matrix6 = Eigen::Matrix<double, 6, 6>;

/// Skew-symmetric matrix [w]x with [w]x v = w x v.
Eigen::Matrix3d skew(const Eigen::Vector3d& w) noexcept;

/// exp([w]x): the rotation by |w| rad about w/|w| (Rodrigues; exact to rounding for small |w|).
Eigen::Matrix3d expSo3(const Eigen::Vector3d& w) noexcept;

/// The rotation vector w with expSo3(w) == R and |w| <= pi.
Eigen::Vector3d logSo3(const Eigen::Matrix3d& R) noexcept;

/// A rigid transform. `T_a_b` names the pose of frame b expressed in frame a: a point with
/// coordinates p_b in frame b has coordinates p_a = T_a_b.translation_mm + T_a_b.rotation * p_b.
/// Translation is in mm; rotation is a proper orthonormal 3x3 matrix.
struct Pose {
  Eigen::Vector3d translation_mm = Eigen::Vector3d::Zero();
  Eigen::Matrix3d rotation = Eigen::Matrix3d::Identity();

  /// The identity (frames coincide).
  static Pose identity() noexcept { return Pose{}; }

  /// From position (mm) and Euler angles (rad) with R = Rz(yaw) * Ry(pitch) * Rx(roll)
  /// (scipy's `Rotation.from_euler('xyz', [roll, pitch, yaw])`, i.e. extrinsic x-y-z).
  static Pose fromXyzRpyRad(double x_mm, double y_mm, double z_mm, double roll_rad,
                            double pitch_rad, double yaw_rad) noexcept;
  /// As fromXyzRpyRad with the angles in degrees.
  static Pose fromXyzRpyDeg(double x_mm, double y_mm, double z_mm, double roll_deg,
                            double pitch_deg, double yaw_deg) noexcept;
  /// From a six-vector (x_mm, y_mm, z_mm, roll_deg, pitch_deg, yaw_deg).
  static Pose fromXyzRpyDeg(const Vector6& xyz_mm_rpy_deg) noexcept;

  /// (x_mm, y_mm, z_mm, roll_rad, pitch_rad, yaw_rad), pitch in [-pi/2, pi/2]. At pitch = +-90 deg
  /// (gimbal lock) roll is reported as 0 and yaw carries the combined angle.
  Vector6 toXyzRpyRad() const noexcept;
  /// (x_mm, y_mm, z_mm, roll_deg, pitch_deg, yaw_deg).
  Vector6 toXyzRpyDeg() const noexcept;

  /// Maps a point given in the child frame into the parent frame.
  Eigen::Vector3d transformPoint(const Eigen::Vector3d& p_child_mm) const noexcept {
    return translation_mm + rotation * p_child_mm;
  }
  /// Composition: (T_a_b * T_b_c) == T_a_c.
  Pose operator*(const Pose& rhs) const noexcept {
    return Pose{translation_mm + rotation * rhs.translation_mm, rotation * rhs.rotation};
  }
  /// T_b_a from T_a_b.
  Pose inverse() const noexcept {
    const Eigen::Matrix3d rt = rotation.transpose();
    return Pose{-(rt * translation_mm), rt};
  }
};

/// Euler-rate matrix E(roll, pitch) with omega = E * (roll_dot, pitch_dot, yaw_dot) for
/// R = Rz(yaw) Ry(pitch) Rx(roll), omega the angular velocity in the parent frame.
Eigen::Matrix3d eulerRateMatrix(double roll_rad, double pitch_rad, double yaw_rad) noexcept;

/// (roll_dot, pitch_dot, yaw_dot) in rad/s from the parent-frame angular velocity (rad/s).
/// Singular at pitch = +-90 deg, where the result is not finite.
Eigen::Vector3d rpyRatesFromAngularVelocity(const Eigen::Vector3d& rpy_rad,
                                            const Eigen::Vector3d& omega_rad_s) noexcept;

}  // namespace petmoco::kin
