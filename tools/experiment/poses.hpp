// SPDX-License-Identifier: MIT
// Poses of the logs as the paper plots them: displacement (mm) and Euler ZYX angles (deg) relative
// to a start pose, in the start pose's frame, and their rates.
#pragma once

#include <Eigen/Core>
#include <Eigen/LU>

#include "lab_run.hpp"
#include "petmoco/kin/pose.hpp"
#include "petmoco/motion/head_pose.hpp"

namespace petmoco::experiment {

constexpr double kRadToDeg = 57.29577951308232;

/// x, y, z (mm) of p in the frame of s0, relative to s0.
inline Eigen::Vector3d displacementMm(const PoseSample& s, const PoseSample& s0) {
  return 1e3 * (s0.R.transpose() * (s.p - s0.p));
}
/// Roll, pitch, yaw (deg) of R0^T R (Euler ZYX).
inline Eigen::Vector3d anglesDeg(const PoseSample& s, const PoseSample& s0) {
  return kRadToDeg * motion::eulerZyxFromRotation(s0.R.transpose() * s.R);
}
/// Velocity (mm/s) in the frame of s0.
inline Eigen::Vector3d velocityMm(const PoseSample& s, const PoseSample& s0) {
  return 1e3 * (s0.R.transpose() * s.v);
}
/// Euler ZYX rates (deg/s) of R0^T R from the angular velocity.
inline Eigen::Vector3d angleRatesDeg(const PoseSample& s, const PoseSample& s0) {
  const Eigen::Vector3d rpy = motion::eulerZyxFromRotation(s0.R.transpose() * s.R);
  const Eigen::Matrix3d E = kin::eulerRateMatrix(rpy.x(), rpy.y(), rpy.z());
  return kRadToDeg * E.inverse() * (s0.R.transpose() * s.w);
}

/// The six plotted axes of a pose relative to a start: x, y, z (mm), roll, pitch, yaw (deg).
inline kin::Vector6 sixAxes(const PoseSample& s, const PoseSample& s0) {
  kin::Vector6 v;
  v.head<3>() = displacementMm(s, s0);
  v.tail<3>() = anglesDeg(s, s0);
  return v;
}

}  // namespace petmoco::experiment
