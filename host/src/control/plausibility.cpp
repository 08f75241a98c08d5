// SPDX-License-Identifier: MIT
// Plausibility monitors (see plausibility.hpp).
#include "petmoco/control/plausibility.hpp"

#include <algorithm>
#include <cmath>

namespace petmoco::control {
namespace {

constexpr double kMmPerM = 1000.0;
constexpr double kSPerNs = 1e-9;
/// The board's time between two samples shorter than the host's by this much: a snapshot whose
/// reply was lost lies between them.
constexpr double kLostSnapshotS = 0.5e-3;

MeasurementFault fault(SafetyReason reason, double value, double limit, int string = 0) noexcept {
  MeasurementFault f;
  f.reason = reason;
  f.value = value;
  f.limit = limit;
  f.string = string;
  return f;
}

/// The board's velocity of string i, capped by the time since its last edge: the edge-timing
/// velocity holds the last four-count period until the next edge, while a string slowing to a
/// stop (a turning point) moves less than one count per RUN.
double heldRate(const EncoderSample& s, int i) noexcept {
  const double v = s.count_rates_cps[i];
  const double run = s.count_run_s[i];
  if (!(run > 0.0)) return v;
  const double cap = 1.0 / run;
  return std::fabs(v) > cap ? std::copysign(cap, v) : v;
}

}  // namespace

void stringLengthLimits(const kin::StringPlatform& platform, double margin_mm,
                        PlausibilityConfig& config) noexcept {
  for (int i = 0; i < kin::kNumStrings; ++i) {
    config.min_length_mm[i] = std::max(0.0, platform.envelopeMinLengths()[i] - margin_mm);
    config.max_length_mm[i] = platform.envelopeMaxLengths()[i] + margin_mm;
  }
}

void PlausibilityMonitor::reset() noexcept {
  frozen_lengths_.setConstant(-1.0);
  have_tcp_ = false;
  frozen_travel_mm_ = 0.0;
  head_motion_run_ = 0;
  follow_run_ = 0;
}

MeasurementFault PlausibilityMonitor::check(const HeadMeasurement& m, const RobotState& robot,
                                            const CompensationTerms& terms,
                                            const RobotCommand& previous) noexcept {
  const PlausibilityConfig& c = config_;
  // 1. Every string within its physical range, and not faster than physics allows.
  for (int i = 0; i < kin::kNumStrings; ++i) {
    const double l = m.lengths_mm[i];
    if (!(l >= c.min_length_mm[i] && l <= c.max_length_mm[i])) {
      const double limit = l < c.min_length_mm[i] ? c.min_length_mm[i] : c.max_length_mm[i];
      return fault(SafetyReason::kStringLengthOutOfRange, l, limit, i + 1);
    }
    const double rate = std::fabs(m.rates_mm_s[i]);
    if (!(rate <= c.max_string_rate_mm_s)) {
      return fault(SafetyReason::kStringRateOutOfRange, rate, c.max_string_rate_mm_s, i + 1);
    }
  }

  // 2. The head motion implied by the measurement and the ring's own motion.
  const double head_v = terms.xdot_d.head<3>().norm();
  const double head_w = terms.xdot_d.tail<3>().norm();
  const bool too_fast =
      !(head_v <= c.max_head_speed_m_s) || !(head_w <= c.max_head_rot_speed_rad_s);
  head_motion_run_ = too_fast ? head_motion_run_ + 1 : 0;
  if (head_motion_run_ >= c.head_motion_cycles) {
    if (!(head_v <= c.max_head_speed_m_s)) {
      return fault(SafetyReason::kImplausibleHeadMotion, head_v, c.max_head_speed_m_s);
    }
    return fault(SafetyReason::kImplausibleHeadMotion, head_w, c.max_head_rot_speed_rad_s);
  }

  // 3. Frozen: the strings do not move at all while the ring does.
  const Eigen::Vector3d tcp = robot.tcp.p_m;
  if (m.lengths_mm == frozen_lengths_) {
    if (have_tcp_) frozen_travel_mm_ += (tcp - previous_tcp_m_).norm() * kMmPerM;
  } else {
    frozen_lengths_ = m.lengths_mm;
    frozen_travel_mm_ = 0.0;
  }
  previous_tcp_m_ = tcp;
  have_tcp_ = true;
  if (frozen_travel_mm_ > c.frozen_travel_mm) {
    return fault(SafetyReason::kMeasurementFrozen, frozen_travel_mm_, c.frozen_travel_mm);
  }

  // 4. The robot's own motion follows the commanded twist.
  if (previous.kind == RobotCommand::Kind::kSpeedl) {
    const Vector6& cmd = previous.twist;
    const double dv = (robot.tcp_twist.head<3>() - cmd.head<3>()).norm();
    const double dw = (robot.tcp_twist.tail<3>() - cmd.tail<3>()).norm();
    const double tol_v = c.follow_tolerance_m_s + c.follow_tolerance_rel * cmd.head<3>().norm();
    const double tol_w = c.follow_tolerance_rad_s + c.follow_tolerance_rel * cmd.tail<3>().norm();
    const bool miss = !(dv <= tol_v) || !(dw <= tol_w);
    follow_run_ = miss ? follow_run_ + 1 : 0;
    if (follow_run_ >= c.follow_cycles) {
      return !(dv <= tol_v) ? fault(SafetyReason::kRobotNotFollowing, dv, tol_v)
                            : fault(SafetyReason::kRobotNotFollowing, dw, tol_w);
    }
  } else {
    follow_run_ = 0;
  }
  return MeasurementFault{};
}

CountRateMonitor::CountRateMonitor(const CountRateConfig& config) noexcept
    : config_(config), window_(std::clamp(config.window, 1, kMaxWindow)) {}

void CountRateMonitor::reset() noexcept {
  have_previous_ = false;
  sum_counts_.fill(0.0);
  sum_rate_.fill(0.0);
  head_ = 0;
  filled_ = 0;
}

MeasurementFault CountRateMonitor::update(const EncoderSample& s) noexcept {
  if (!s.rates_valid || (have_previous_ && s.t_ns <= previous_.t_ns)) {
    reset();
    if (s.rates_valid) {
      previous_ = s;
      have_previous_ = true;
    }
    return MeasurementFault{};
  }
  if (!have_previous_) {
    previous_ = s;
    have_previous_ = true;
    return MeasurementFault{};
  }
  const double host_dt = static_cast<double>(s.t_ns - previous_.t_ns) * kSPerNs;
  double dt = host_dt;
  if (s.board_time_s > 0.0 && previous_.board_time_s > 0.0) {  // both known (0: unknown)
    dt = s.board_time_s - previous_.board_time_s;
    // A reply lost after the board took its snapshot leaves that interval out of the board's
    // time but not out of the counts: restart the window rather than call it a mismatch.
    if (!(dt > 0.0) || dt < host_dt - kLostSnapshotS) dt = -1.0;
  }
  // Too long to integrate the velocity across (CountRateConfig::max_interval_s): restart too.
  if (!(dt > 0.0) || dt > config_.max_interval_s) {
    reset();
    previous_ = s;
    have_previous_ = true;
    return MeasurementFault{};
  }
  auto& dc = d_counts_[static_cast<std::size_t>(head_)];
  auto& dr = d_rate_[static_cast<std::size_t>(head_)];
  for (int i = 0; i < kin::kNumStrings; ++i) {
    const auto k = static_cast<std::size_t>(i);
    if (filled_ == window_) {
      sum_counts_[k] -= dc[k];
      sum_rate_[k] -= dr[k];
    }
    dc[k] = static_cast<double>(s.counts[k]) - static_cast<double>(previous_.counts[k]);
    dr[k] = 0.5 * (heldRate(s, i) + heldRate(previous_, i)) * dt;  // trapezoid
    sum_counts_[k] += dc[k];
    sum_rate_[k] += dr[k];
  }
  head_ = (head_ + 1) % window_;
  if (filled_ < window_) ++filled_;
  previous_ = s;
  if (filled_ < window_) return MeasurementFault{};
  for (int i = 0; i < kin::kNumStrings; ++i) {
    const auto k = static_cast<std::size_t>(i);
    const double mismatch = std::fabs(sum_counts_[k] - sum_rate_[k]);
    const double limit =
        config_.tolerance_counts + config_.tolerance_rel * std::fabs(sum_counts_[k]);
    if (!(mismatch <= limit)) {
      MeasurementFault f;
      f.reason = SafetyReason::kCountRateMismatch;
      f.value = mismatch;
      f.limit = limit;
      f.string = i + 1;
      return f;
    }
  }
  return MeasurementFault{};
}

}  // namespace petmoco::control
