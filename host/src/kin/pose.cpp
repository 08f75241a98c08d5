// SPDX-License-Identifier: MIT
// Pose helpers: Euler ZYX conversions and the SO(3) exponential and logarithm.
#include "petmoco/kin/pose.hpp"

#include <cmath>

namespace petmoco::kin {
namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kDegPerRad = 180.0 / kPi;

}  // namespace

Eigen::Matrix3d skew(const Eigen::Vector3d& w) noexcept {
  Eigen::Matrix3d s;
  s << 0.0, -w.z(), w.y(), w.z(), 0.0, -w.x(), -w.y(), w.x(), 0.0;
  return s;
}

Eigen::Matrix3d expSo3(const Eigen::Vector3d& w) noexcept {
  const double theta_sq = w.squaredNorm();
  double a = 0.0;  // sin(theta)/theta
  double b = 0.0;  // (1 - cos(theta))/theta^2
  if (theta_sq < 1e-8) {
    // Taylor series; the next terms are below 1e-17 relative for theta < 1e-4.
    a = 1.0 - theta_sq / 6.0;
    b = 0.5 - theta_sq / 24.0;
  } else {
    const double theta = std::sqrt(theta_sq);
    a = std::sin(theta) / theta;
    b = (1.0 - std::cos(theta)) / theta_sq;
  }
  const Eigen::Matrix3d k = skew(w);
  return Eigen::Matrix3d::Identity() + a * k + b * (k * k);
}

Eigen::Vector3d logSo3(const Eigen::Matrix3d& R) noexcept {
  Eigen::Quaterniond q(R);
  if (q.w() < 0.0) q.coeffs() = -q.coeffs();
  const Eigen::Vector3d v = q.vec();
  const double s = v.norm();
  if (s < 1e-12) return 2.0 * v;  // 2*atan2(s, w)/s -> 2 as s -> 0 (w -> 1)
  return (2.0 * std::atan2(s, q.w()) / s) * v;
}

Pose Pose::fromXyzRpyRad(double x_mm, double y_mm, double z_mm, double roll_rad, double pitch_rad,
                         double yaw_rad) noexcept {
  Pose pose;
  pose.translation_mm = Eigen::Vector3d(x_mm, y_mm, z_mm);
  pose.rotation = (Eigen::AngleAxisd(yaw_rad, Eigen::Vector3d::UnitZ()) *
                   Eigen::AngleAxisd(pitch_rad, Eigen::Vector3d::UnitY()) *
                   Eigen::AngleAxisd(roll_rad, Eigen::Vector3d::UnitX()))
                      .toRotationMatrix();
  return pose;
}

Pose Pose::fromXyzRpyDeg(double x_mm, double y_mm, double z_mm, double roll_deg, double pitch_deg,
                         double yaw_deg) noexcept {
  return fromXyzRpyRad(x_mm, y_mm, z_mm, roll_deg / kDegPerRad, pitch_deg / kDegPerRad,
                       yaw_deg / kDegPerRad);
}

Pose Pose::fromXyzRpyDeg(const Vector6& xyz_mm_rpy_deg) noexcept {
  const Vector6& v = xyz_mm_rpy_deg;
  return fromXyzRpyDeg(v(0), v(1), v(2), v(3), v(4), v(5));
}

Vector6 Pose::toXyzRpyRad() const noexcept {
  const Eigen::Matrix3d& r = rotation;
  Vector6 out;
  out.head<3>() = translation_mm;
  // R(2,0) = -sin(pitch); R(2,1) = cos(pitch) sin(roll); R(2,2) = cos(pitch) cos(roll);
  // R(1,0) = sin(yaw) cos(pitch); R(0,0) = cos(yaw) cos(pitch).
  const double cp = std::hypot(r(0, 0), r(1, 0));
  out(4) = std::atan2(-r(2, 0), cp);
  if (cp > 1e-12) {
    out(3) = std::atan2(r(2, 1), r(2, 2));
    out(5) = std::atan2(r(1, 0), r(0, 0));
  } else {
    // Gimbal lock: only yaw - roll (pitch = +90 deg) or yaw + roll (-90 deg) is defined.
    out(3) = 0.0;
    out(5) = std::atan2(-r(0, 1), r(1, 1));
  }
  return out;
}

Vector6 Pose::toXyzRpyDeg() const noexcept {
  Vector6 out = toXyzRpyRad();
  out.tail<3>() *= kDegPerRad;
  return out;
}

Eigen::Matrix3d eulerRateMatrix(double /*roll_rad*/, double pitch_rad, double yaw_rad) noexcept {
  // omega = yaw_dot z + Rz(yaw) pitch_dot y + Rz(yaw) Ry(pitch) roll_dot x; roll does not enter.
  const double cy = std::cos(yaw_rad);
  const double sy = std::sin(yaw_rad);
  const double cp = std::cos(pitch_rad);
  const double sp = std::sin(pitch_rad);
  Eigen::Matrix3d e;
  e << cy * cp, -sy, 0.0, sy * cp, cy, 0.0, -sp, 0.0, 1.0;
  return e;
}

Eigen::Vector3d rpyRatesFromAngularVelocity(const Eigen::Vector3d& rpy_rad,
                                            const Eigen::Vector3d& omega_rad_s) noexcept {
  // Closed-form inverse of eulerRateMatrix (det = cos(pitch)).
  const double cy = std::cos(rpy_rad(2));
  const double sy = std::sin(rpy_rad(2));
  const double cp = std::cos(rpy_rad(1));
  const double sp = std::sin(rpy_rad(1));
  const double roll_dot = (cy * omega_rad_s.x() + sy * omega_rad_s.y()) / cp;
  const double pitch_dot = -sy * omega_rad_s.x() + cy * omega_rad_s.y();
  const double yaw_dot = omega_rad_s.z() + sp * roll_dot;
  return Eigen::Vector3d(roll_dot, pitch_dot, yaw_dot);
}

}  // namespace petmoco::kin
