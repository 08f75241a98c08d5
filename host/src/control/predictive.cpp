// SPDX-License-Identifier: MIT
// PredictiveCompensator: the robot's speedl response model predicts the ring, the estimated
// relative motion predicts the head, and the command targets the pose difference at the time the
// command acts (docs/control.md, "Predictive compensation").
#include "petmoco/control/predictive.hpp"

#include <algorithm>
#include <cmath>

namespace petmoco::control {
namespace {

constexpr double kMmPerM = 1000.0;
constexpr double kSPerNs = 1e-9;
constexpr double kPi = 3.14159265358979323846;
constexpr int kIterations = 3;

// Scales the linear and angular parts of `x` so that their norms stay within the limits.
bool boundTwist(Vector6& x, double lin, double rot) noexcept {
  bool clipped = false;
  const double nl = x.head<3>().norm();
  const double nr = x.tail<3>().norm();
  if (nl > lin) {
    x.head<3>() *= lin / nl;
    clipped = true;
  }
  if (nr > rot) {
    x.tail<3>() *= rot / nr;
    clipped = true;
  }
  return clipped;
}

}  // namespace

PredictiveCompensator::PredictiveCompensator(const PredictiveConfig& config) noexcept
    : config_(config) {}

void PredictiveCompensator::reset() noexcept {
  sent_count_ = 0;
  sent_head_ = 0;
}

std::int64_t PredictiveCompensator::applicationTime(std::int64_t sent_ns) const noexcept {
  const double T = config_.robot.period_s;
  const double latency = std::max(config_.robot.command_latency_s, 0.0);
  const double cycles = std::floor(latency / T + 1e-9) + 1.0;
  return sent_ns + static_cast<std::int64_t>(std::llround(cycles * T / kSPerNs));
}

const Vector6& PredictiveCompensator::commandAt(std::int64_t t_ns,
                                                const Vector6& fallback) const noexcept {
  for (int i = sent_count_ - 1; i >= 0; --i) {
    const Sent& s = sent_[(sent_head_ + i) % kHistory];
    if (s.applies_ns <= t_ns) return s.twist;
  }
  return fallback;
}

void PredictiveCompensator::commandSent(const Vector6& tcp_twist) noexcept {
  Sent s;
  s.t_ns = now_ns_;
  s.applies_ns = applicationTime(now_ns_);
  // The ring moves with the TCP as one body: v_ring = v_tcp + omega x r.
  s.twist.tail<3>() = tcp_twist.tail<3>();
  s.twist.head<3>() = tcp_twist.head<3>() + tcp_twist.tail<3>().cross(lever_m_);
  if (sent_count_ < kHistory) {
    sent_[(sent_head_ + sent_count_) % kHistory] = s;
    ++sent_count_;
  } else {
    sent_[sent_head_] = s;
    sent_head_ = (sent_head_ + 1) % kHistory;
  }
}

Vector6 PredictiveCompensator::ringDisplacement(const Vector6& v_actual, const Vector6& v_target,
                                                const Vector6& next, std::int64_t next_start_ns,
                                                double horizon_s) const noexcept {
  const double T = config_.robot.period_s;
  const double tau = config_.robot.servo_time_constant_s;
  const double a = config_.speedl_acceleration_m_s2;
  // The lag is integrated exactly for a linearly moving target, so steps of a quarter cycle only
  // approximate where a ramp ends inside a step.
  const int steps = std::max(1, static_cast<int>(std::ceil(horizon_s / std::min(T / 4.0, 1e-3))));
  const double h = horizon_s / steps;
  const double e = tau > 1e-9 ? std::exp(-h / tau) : 0.0;
  Vector6 ref = v_target;
  Vector6 act = v_actual;
  Vector6 disp = Vector6::Zero();
  for (int k = 0; k < steps; ++k) {
    const std::int64_t t_ns =
        now_ns_ + static_cast<std::int64_t>(std::llround((k + 0.5) * h / kSPerNs));
    const Vector6& target = t_ns >= next_start_ns ? next : commandAt(t_ns, v_target);
    // speedl: linear in twist space, position and orientation synchronised (a for both).
    const Vector6 d = target - ref;
    const double t_need = std::max(d.head<3>().norm(), d.tail<3>().norm()) / a;
    const Vector6 ref0 = ref;
    if (t_need <= h) {
      ref = target;
    } else {
      ref += d * (h / t_need);
    }
    if (tau > 1e-9) {
      // The lag y' = (u - y) / tau driven by u moving linearly from ref0 to ref, solved exactly:
      // y(t) = u(t) - s tau + c exp(-t / tau), c = y0 - u0 + s tau; its integral over the step.
      const Vector6 slope = (ref - ref0) / h;
      const Vector6 c = act - ref0 + slope * tau;
      disp += ref0 * h + slope * (0.5 * h * h) - slope * (tau * h) + c * (tau * (1.0 - e));
      act = ref - slope * tau + c * e;
    } else {
      disp += 0.5 * (ref0 + ref) * h;
      act = ref;
    }
  }
  return disp;
}

const PredictiveTerms& PredictiveCompensator::step(const HeadMeasurement& m,
                                                   const RobotState& robot,
                                                   std::int64_t now_ns) noexcept {
  now_ns_ = now_ns;
  PredictiveTerms& p = terms_;
  p.bounded = false;
  CompensationTerms& t = p.terms;
  const Eigen::Matrix3d R_base_ring = robot.tcp.rotation * config_.R_tcp_ring;
  lever_m_ = robot.tcp.rotation * config_.p_tcp_ring_m;

  // Measurement (ring frame, mm and rad) into the base frame (m and rad).
  Vector6 e_dd = Vector6::Zero();
  t.e_x.head<3>() = R_base_ring * m.e_x.head<3>() / kMmPerM;
  t.e_x.tail<3>() = R_base_ring * m.e_x.tail<3>();
  t.e_xdot.head<3>() = R_base_ring * m.e_xdot.head<3>() / kMmPerM;
  t.e_xdot.tail<3>() = R_base_ring * m.e_xdot.tail<3>();
  if (config_.use_acceleration) {
    e_dd.head<3>() = R_base_ring * m.e_xddot.head<3>() / kMmPerM;
    e_dd.tail<3>() = R_base_ring * m.e_xddot.tail<3>();
  }

  // The ring's twist now (actual) and the commanded twist it is following (target).
  const Eigen::Vector3d omega_m = robot.tcp_twist.tail<3>();
  t.xdot_m.head<3>() = robot.tcp_twist.head<3>() + omega_m.cross(lever_m_);
  t.xdot_m.tail<3>() = omega_m;
  Vector6 v_target = t.xdot_m;
  if (robot.has_target) {
    const Eigen::Vector3d omega_t = robot.tcp_twist_target.tail<3>();
    v_target.head<3>() = robot.tcp_twist_target.head<3>() + omega_t.cross(lever_m_);
    v_target.tail<3>() = omega_t;
  }
  const double tau = config_.robot.servo_time_constant_s;
  const Vector6 ring_accel = tau > 1e-9 ? Vector6((v_target - t.xdot_m) / tau) : Vector6::Zero();

  // The relative pose now, from the measurement's age.
  const double age =
      std::clamp(static_cast<double>(now_ns - m.t_ns) * kSPerNs, 0.0, config_.max_horizon_s);
  const Vector6 e_now = t.e_x + t.e_xdot * age + 0.5 * e_dd * age * age;

  // The head: its twist and acceleration now, bounded.
  Vector6 v_head = t.xdot_m + t.e_xdot + e_dd * age;
  Vector6 a_head = config_.use_acceleration ? Vector6(ring_accel + e_dd) : Vector6::Zero();
  p.bounded |= boundTwist(v_head, config_.max_head_speed_m_s, config_.max_head_rot_speed_rad_s);
  p.bounded |= boundTwist(a_head, config_.max_head_accel_m_s2, config_.max_head_rot_accel_rad_s2);

  // The command sent now acts from the next cycle start (plus the latency); its effect on the
  // position is centred half a cycle later plus the servo lag.
  const std::int64_t start_ns = applicationTime(now_ns);
  const double horizon = std::min(
      static_cast<double>(start_ns - now_ns) * kSPerNs + 0.5 * config_.robot.period_s + tau,
      config_.max_horizon_s);
  p.horizon_s = horizon + age;
  const Vector6 head_disp = v_head * horizon + 0.5 * a_head * horizon * horizon;
  Vector6 v_head_then = v_head + a_head * horizon;
  p.bounded |=
      boundTwist(v_head_then, config_.max_head_speed_m_s, config_.max_head_rot_speed_rad_s);

  // The command: u = v_head(t*) + K e_pred(t*), with e_pred depending on u through the model.
  const double kt = config_.kp_translation_per_s;
  const double kr = config_.kp_rotation_per_s;
  Vector6 K;
  K << kt, kt, kt, kr, kr, kr;
  Vector6 u = v_head_then;
  Vector6 e_pred = e_now;
  for (int i = 0; i < kIterations; ++i) {
    e_pred = e_now + head_disp - ringDisplacement(t.xdot_m, v_target, u, start_ns, horizon);
    u = v_head_then + K.cwiseProduct(e_pred);
  }
  e_pred = e_now + head_disp - ringDisplacement(t.xdot_m, v_target, u, start_ns, horizon);
  p.e_predicted = e_pred;

  t.xdot_d = v_head_then;
  t.delta_t_mm = m.e_x.head<3>().norm();
  t.delta_r_deg = m.e_x.tail<3>().norm() * 180.0 / kPi;
  t.k_e_t = 1.0;
  t.k_e_r = 1.0;
  t.xdot_c = u;
  const Eigen::Vector3d omega_c = u.tail<3>();
  t.tcp_twist.head<3>() = u.head<3>() - omega_c.cross(lever_m_);
  t.tcp_twist.tail<3>() = omega_c;

  // The predicted relative pose as the helmet in the ring frame (mm), for the clearance check.
  p.T_ring_helmet_predicted.translation_mm = R_base_ring.transpose() * e_pred.head<3>() * kMmPerM;
  p.T_ring_helmet_predicted.rotation =
      kin::expSo3(Eigen::Vector3d(R_base_ring.transpose() * e_pred.tail<3>()));
  return p;
}

}  // namespace petmoco::control
