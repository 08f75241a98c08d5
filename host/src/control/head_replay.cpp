// SPDX-License-Identifier: MIT
// UR3 head replay: x_dot_c = x_dot_d + K_p (x_d(next) - x_pred), every 16.7 ms.
#include "petmoco/control/head_replay.hpp"

#include <cmath>
#include <string>

#include "petmoco/error.hpp"

namespace petmoco::control {
namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kRadPerDeg = kPi / 180.0;
constexpr double kMPerMm = 1e-3;

}  // namespace

HeadReplayTerms computeHeadReplay(const DesiredState& desired_next, const Vector6& xdot_d,
                                  const RobotPose& measured, const Vector6& measured_twist,
                                  const HeadReplayConfig& config) noexcept {
  HeadReplayTerms out;
  const double T = config.period_s;
  out.predicted.p_m = measured.p_m + T * measured_twist.head<3>();
  out.predicted.rotation = kin::expSo3(T * measured_twist.tail<3>()) * measured.rotation;
  out.e_x.head<3>() = desired_next.pose.p_m - out.predicted.p_m;
  out.e_x.tail<3>() = kin::logSo3(desired_next.pose.rotation * out.predicted.rotation.transpose());
  out.xdot_c.head<3>() = xdot_d.head<3>() + config.kp_translation_per_s * out.e_x.head<3>();
  out.xdot_c.tail<3>() = xdot_d.tail<3>() + config.kp_rotation_per_s * out.e_x.tail<3>();
  return out;
}

DesiredState desiredFromSample(const motion::TrajectorySample& sample,
                               const RobotPose& T_base_origin) noexcept {
  const auto& x = sample.pose;
  const auto& v = sample.velocity;
  const kin::Pose local = kin::Pose::fromXyzRpyDeg(x[0], x[1], x[2], x[3], x[4], x[5]);
  const Eigen::Vector3d rpy_rad(x[3] * kRadPerDeg, x[4] * kRadPerDeg, x[5] * kRadPerDeg);
  const Eigen::Vector3d rpy_rate(v[3] * kRadPerDeg, v[4] * kRadPerDeg, v[5] * kRadPerDeg);
  const Eigen::Vector3d omega_local =
      kin::eulerRateMatrix(rpy_rad.x(), rpy_rad.y(), rpy_rad.z()) * rpy_rate;
  const Eigen::Vector3d v_local(v[0] * kMPerMm, v[1] * kMPerMm, v[2] * kMPerMm);

  DesiredState out;
  out.pose.p_m = T_base_origin.p_m + T_base_origin.rotation * (local.translation_mm * kMPerMm);
  out.pose.rotation = T_base_origin.rotation * local.rotation;
  out.twist.head<3>() = T_base_origin.rotation * v_local;
  out.twist.tail<3>() = T_base_origin.rotation * omega_local;
  return out;
}

HeadReplayController::HeadReplayController(const motion::Trajectory& trajectory,
                                           const RobotPose& T_base_origin, HeadReplayConfig config)
    : trajectory_(trajectory), T_base_origin_(T_base_origin), config_(config) {
  if (trajectory_.samples.empty()) throw ConfigError("head replay: the trajectory is empty");
  if (!(trajectory_.rate_hz > 0.0)) {
    throw ConfigError("head replay: trajectory rate must be positive, got " +
                      std::to_string(trajectory_.rate_hz));
  }
  if (!(config_.period_s > 0.0)) throw ConfigError("head replay: period_s must be positive");
}

HeadReplayTerms HeadReplayController::step(std::size_t k, const RobotPose& measured,
                                           const Vector6& measured_twist) const noexcept {
  const std::size_t n = trajectory_.samples.size();
  const std::size_t last = n - 1;
  const std::size_t next = k + 1 < n ? k + 1 : last;
  const DesiredState target = desiredFromSample(trajectory_.samples[next], T_base_origin_);
  Vector6 feed_forward = Vector6::Zero();
  if (k < last) feed_forward = desiredFromSample(trajectory_.samples[k], T_base_origin_).twist;
  return computeHeadReplay(target, feed_forward, measured, measured_twist, config_);
}

DesiredState HeadReplayController::desired(std::size_t k) const noexcept {
  const std::size_t n = trajectory_.samples.size();
  return desiredFromSample(trajectory_.samples[k < n ? k : n - 1], T_base_origin_);
}

}  // namespace petmoco::control
