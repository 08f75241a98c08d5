// SPDX-License-Identifier: MIT
// Safety monitors: every stop is a logged value with its reason, the value and the limit.
#include "petmoco/control/safety.hpp"

#include <cmath>
#include <limits>

namespace petmoco::control {
namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kNsPerMs = 1e6;

bool allFinite(const Vector6& v) noexcept {
  for (int i = 0; i < 6; ++i) {
    if (!std::isfinite(v[i])) return false;
  }
  return true;
}

}  // namespace

const char* toString(SafetyReason reason) noexcept {
  switch (reason) {
    case SafetyReason::kNone:
      return "none";
    case SafetyReason::kOperatorStop:
      return "operator stop";
    case SafetyReason::kNoMeasurement:
      return "no measurement";
    case SafetyReason::kStaleMeasurement:
      return "stale measurement";
    case SafetyReason::kFkNotConverged:
      return "forward kinematics not converged";
    case SafetyReason::kFkNearSingular:
      return "forward kinematics near singular";
    case SafetyReason::kFkImplausible:
      return "forward kinematics implausible";
    case SafetyReason::kPoseOutOfRange:
      return "helmet pose out of range";
    case SafetyReason::kNonFiniteMeasurement:
      return "non-finite measurement";
    case SafetyReason::kClearance:
      return "clearance below stop threshold";
    case SafetyReason::kRobotNotReady:
      return "robot not ready";
    case SafetyReason::kRobotStateStale:
      return "robot state stale";
    case SafetyReason::kTcpSpeed:
      return "measured TCP speed over limit";
    case SafetyReason::kNonFiniteCommand:
      return "non-finite command";
    case SafetyReason::kSendFailed:
      return "command send failed";
    case SafetyReason::kLoopStall:
      return "loop stalled";
    case SafetyReason::kRobotTimeJump:
      return "robot packets skipped";
    case SafetyReason::kLogFailed:
      return "log write failed";
    case SafetyReason::kStringLengthOutOfRange:
      return "string length out of range";
    case SafetyReason::kStringRateOutOfRange:
      return "string rate out of range";
    case SafetyReason::kCountRateMismatch:
      return "encoder velocity disagrees with counts";
    case SafetyReason::kImplausibleHeadMotion:
      return "implausible head motion";
    case SafetyReason::kMeasurementFrozen:
      return "measurement frozen while the ring moved";
    case SafetyReason::kRobotNotFollowing:
      return "robot not following the commands";
    case SafetyReason::kOperatorClear:
      return "operator cleared the stop";
    case SafetyReason::kClearanceWarning:
      return "clearance below warning threshold";
    case SafetyReason::kSpeedLimited:
      return "commanded TCP speed limited";
    case SafetyReason::kAccelerationLimited:
      return "commanded TCP acceleration limited";
  }
  return "unknown";
}

bool isStop(SafetyReason reason) noexcept {
  switch (reason) {
    case SafetyReason::kNone:
    case SafetyReason::kClearanceWarning:
    case SafetyReason::kSpeedLimited:
    case SafetyReason::kAccelerationLimited:
    case SafetyReason::kOperatorClear:
      return false;
    default:
      return true;
  }
}

void EventLog::push(const SafetyEvent& event) noexcept {
  if (size_ == kCapacity) {
    ++dropped_;
    return;
  }
  events_[(head_ + size_) % kCapacity] = event;
  ++size_;
}

bool EventLog::pop(SafetyEvent& out) noexcept {
  if (size_ == 0) return false;
  out = events_[head_];
  head_ = (head_ + 1) % kCapacity;
  --size_;
  return true;
}

double boreClearanceMm(const kin::Pose& T_ring_helmet, const ClearanceConfig& config) noexcept {
  // Ellipse point k in the ring frame: c + cos(phi_k) u + sin(phi_k) w with c the centre, u and w
  // the rotated semi-axes; only x and y matter for the distance from the ring axis. cos/sin of
  // phi_k = k * 2 pi / N advance by a rotation (no trigonometry per point; the recurrence's
  // rounding stays below 1e-13 over 120 steps).
  const Eigen::Matrix3d& R = T_ring_helmet.rotation;
  const Eigen::Vector3d c = T_ring_helmet.translation_mm + R.col(2) * config.helmet_plane_z_mm;
  const Eigen::Vector3d u = R.col(0) * config.helmet_semi_x_mm;
  const Eigen::Vector3d w = R.col(1) * config.helmet_semi_y_mm;
  const double step = 2.0 * kPi / kClearanceSamples;
  const double cos_step = std::cos(step);
  const double sin_step = std::sin(step);
  double cs = 1.0, sn = 0.0;
  double max_r_sq = 0.0;
  for (int k = 0; k < kClearanceSamples; ++k) {
    const double x = c.x() + cs * u.x() + sn * w.x();
    const double y = c.y() + cs * u.y() + sn * w.y();
    const double r_sq = x * x + y * y;
    if (r_sq > max_r_sq || !std::isfinite(r_sq)) max_r_sq = r_sq;
    const double next_cs = cs * cos_step - sn * sin_step;
    sn = sn * cos_step + cs * sin_step;
    cs = next_cs;
  }
  return config.bore_radius_mm - std::sqrt(max_r_sq);
}

void SafetyMonitor::report(const SafetyEvent& event) noexcept {
  if (isStop(event.reason) && !stopped()) first_stop_ = event;
  log_.push(event);
}

SafetyReason SafetyMonitor::stop(std::int64_t t_ns, SafetyReason reason, double value,
                                 double limit) noexcept {
  report(SafetyEvent{t_ns, reason, value, limit});
  return reason;
}

bool SafetyMonitor::clear(std::int64_t now_ns) noexcept {
  if (!stopped()) return false;
  const SafetyReason cleared = first_stop_.reason;
  reset();
  log_.push(SafetyEvent{now_ns, SafetyReason::kOperatorClear, static_cast<double>(cleared), 0.0});
  return true;
}

void SafetyMonitor::reset() noexcept {
  first_stop_ = SafetyEvent{};
  previous_command_.setZero();
  clearance_warning_ = speed_limited_ = accel_limited_ = false;
}

SafetyReason SafetyMonitor::checkMeasurement(const HeadMeasurement* m, std::int64_t now_ns,
                                             double& clearance_mm) noexcept {
  clearance_mm = std::numeric_limits<double>::quiet_NaN();
  if (m == nullptr) return stop(now_ns, SafetyReason::kNoMeasurement, 0.0, 0.0);
  const std::int64_t age_ns = now_ns - m->t_ns;
  if (age_ns > config_.max_measurement_age_ns) {
    return stop(now_ns, SafetyReason::kStaleMeasurement, static_cast<double>(age_ns) / kNsPerMs,
                static_cast<double>(config_.max_measurement_age_ns) / kNsPerMs);
  }
  switch (m->fk_status) {
    case kin::FkStatus::kConverged:
      break;
    case kin::FkStatus::kNotConverged:
      return stop(now_ns, SafetyReason::kFkNotConverged, m->fk_residual_mm, 0.0);
    case kin::FkStatus::kImplausible:
      return stop(now_ns, SafetyReason::kFkImplausible, m->fk_residual_mm, 0.0);
    case kin::FkStatus::kNearSingular:
      if (config_.stop_on_near_singular) {
        return stop(now_ns, SafetyReason::kFkNearSingular, m->fk_condition, 0.0);
      }
      break;
  }
  const double offset_mm = m->T_ring_helmet.translation_mm.norm();
  const double angle_deg = kin::logSo3(m->T_ring_helmet.rotation).norm() * 180.0 / kPi;
  if (!(offset_mm <= config_.max_offset_mm)) {
    return stop(now_ns, SafetyReason::kPoseOutOfRange, offset_mm, config_.max_offset_mm);
  }
  if (!(angle_deg <= config_.max_offset_deg)) {
    return stop(now_ns, SafetyReason::kPoseOutOfRange, angle_deg, config_.max_offset_deg);
  }
  if (m->fault.reason != SafetyReason::kNone) {
    return stop(now_ns, m->fault.reason, m->fault.value, m->fault.limit);
  }
  if (!allFinite(m->e_x) || !allFinite(m->e_xdot)) {
    return stop(now_ns, SafetyReason::kNonFiniteMeasurement,
                std::numeric_limits<double>::quiet_NaN(), 0.0);
  }
  clearance_mm = boreClearanceMm(m->T_ring_helmet, config_.clearance);
  if (!(clearance_mm >= config_.clearance.stop_mm)) {
    return stop(now_ns, SafetyReason::kClearance, clearance_mm, config_.clearance.stop_mm);
  }
  const bool warn = clearance_mm < config_.clearance.warning_mm;
  if (warn && !clearance_warning_) {
    report(SafetyEvent{now_ns, SafetyReason::kClearanceWarning, clearance_mm,
                       config_.clearance.warning_mm});
  }
  clearance_warning_ = warn;
  return SafetyReason::kNone;
}

SafetyReason SafetyMonitor::checkRobot(const RobotState& robot, std::int64_t now_ns) noexcept {
  if (!robot.ready) return stop(now_ns, SafetyReason::kRobotNotReady, 0.0, 0.0);
  const std::int64_t gap_ns = now_ns - robot.t_ns;
  if (gap_ns > config_.max_robot_gap_ns) {
    return stop(now_ns, SafetyReason::kRobotStateStale, static_cast<double>(gap_ns) / kNsPerMs,
                static_cast<double>(config_.max_robot_gap_ns) / kNsPerMs);
  }
  const double speed = robot.tcp_twist.head<3>().norm();
  const double speed_stop = config_.stop_speed_factor * config_.max_tcp_speed_m_s;
  if (!(speed <= speed_stop)) return stop(now_ns, SafetyReason::kTcpSpeed, speed, speed_stop);
  const double rot_speed = robot.tcp_twist.tail<3>().norm();
  const double rot_stop = config_.stop_speed_factor * config_.max_tcp_rot_speed_rad_s;
  if (!(rot_speed <= rot_stop)) return stop(now_ns, SafetyReason::kTcpSpeed, rot_speed, rot_stop);
  return SafetyReason::kNone;
}

SafetyReason SafetyMonitor::limitCommand(Vector6& twist, double dt_s,
                                         std::int64_t now_ns) noexcept {
  if (!allFinite(twist)) {
    return stop(now_ns, SafetyReason::kNonFiniteCommand, std::numeric_limits<double>::quiet_NaN(),
                0.0);
  }
  // Speed: scale each part down to its limit (keeps the direction).
  bool speed_limited = false;
  const double v = twist.head<3>().norm();
  if (v > config_.max_tcp_speed_m_s) {
    twist.head<3>() *= config_.max_tcp_speed_m_s / v;
    speed_limited = true;
  }
  const double w = twist.tail<3>().norm();
  if (w > config_.max_tcp_rot_speed_rad_s) {
    twist.tail<3>() *= config_.max_tcp_rot_speed_rad_s / w;
    speed_limited = true;
  }
  if (speed_limited) {
    ++speed_limited_cycles_;
    if (!speed_limited_) {
      report(SafetyEvent{now_ns, SafetyReason::kSpeedLimited, std::fmax(v, w),
                         config_.max_tcp_speed_m_s});
    }
  }
  speed_limited_ = speed_limited;

  // Acceleration: limit the change from the previous command.
  bool accel_limited = false;
  if (dt_s > 0.0 && std::isfinite(dt_s)) {
    const Eigen::Vector3d dv = twist.head<3>() - previous_command_.head<3>();
    const double max_dv = config_.max_tcp_accel_m_s2 * dt_s;
    const double dv_norm = dv.norm();
    if (dv_norm > max_dv) {
      twist.head<3>() = previous_command_.head<3>() + dv * (max_dv / dv_norm);
      accel_limited = true;
    }
    const Eigen::Vector3d dw = twist.tail<3>() - previous_command_.tail<3>();
    const double max_dw = config_.max_tcp_rot_accel_rad_s2 * dt_s;
    const double dw_norm = dw.norm();
    if (dw_norm > max_dw) {
      twist.tail<3>() = previous_command_.tail<3>() + dw * (max_dw / dw_norm);
      accel_limited = true;
    }
    if (accel_limited) {
      ++accel_limited_cycles_;
      if (!accel_limited_) {
        report(SafetyEvent{now_ns, SafetyReason::kAccelerationLimited, dv_norm / dt_s,
                           config_.max_tcp_accel_m_s2});
      }
    }
  }
  accel_limited_ = accel_limited;
  previous_command_ = twist;
  return SafetyReason::kNone;
}

}  // namespace petmoco::control
