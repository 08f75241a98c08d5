// SPDX-License-Identifier: MIT
// EdgeTimingKalman: constant-acceleration Kalman filter over edge position, cycle velocity and
// QTR1/QTR5 acceleration, each measured at its own time (docs/filters.md).
#include "petmoco/filter/edge_timing_kalman.hpp"

#include <algorithm>
#include <cmath>

namespace petmoco::filter {
namespace {

constexpr double kGateSigma = 8.0;         // innovations beyond this many sigma are skipped,
constexpr int kMaxGated = 2;               // but never more than this many in a row
constexpr double kBoundVariance = 2.5e-3;  // counts^2: the count interval's edges are exact
constexpr double kMinVariance = 1e-9;
constexpr double kMaxGapS = 0.5;  // a longer gap restarts the filter

}  // namespace

EdgeTimingKalman::EdgeTimingKalman(const EdgeTimingKalmanConfig& config) noexcept
    : config_(config) {}

void EdgeTimingKalman::reset(std::int32_t count, double t_s) noexcept {
  x_ << static_cast<double>(count) + 0.5, 0.0, 0.0;
  P_.setZero();
  P_(0, 0) = 1.0 / 12.0;
  P_(1, 1) = config_.initial_velocity_sd * config_.initial_velocity_sd;
  P_(2, 2) = config_.initial_acceleration_sd * config_.initial_acceleration_sd;
  t_s_ = t_s;
  last_count_ = count;
  last_edge_t_s_ = -1e300;
  initialised_ = true;
  gated_ = 0;
  publish();
}

void EdgeTimingKalman::propagate(double dt) noexcept {
  if (!(dt > 0.0)) return;
  const double dt2 = dt * dt;
  const double dt3 = dt2 * dt;
  Eigen::Matrix3d F;
  F << 1.0, dt, 0.5 * dt2, 0.0, 1.0, dt, 0.0, 0.0, 1.0;
  const double q = config_.jerk_psd;
  Eigen::Matrix3d Q;
  Q << dt2 * dt3 / 20.0, dt2 * dt2 / 8.0, dt3 / 6.0,  //
      dt2 * dt2 / 8.0, dt3 / 3.0, dt2 / 2.0,          //
      dt3 / 6.0, dt2 / 2.0, dt;
  x_ = F * x_;
  P_ = F * P_ * F.transpose() + q * Q;
}

void EdgeTimingKalman::measure(const Eigen::Vector3d& h, double z, double r) noexcept {
  const Eigen::Vector3d Ph = P_ * h;
  const double s = h.dot(Ph) + std::max(r, kMinVariance);
  const double innovation = z - h.dot(x_);
  if (!(s > 0.0) || !std::isfinite(innovation)) return;
  // An innovation far outside the filter's own uncertainty is skipped once or twice (a junk
  // sample); when the measurements keep disagreeing, the filter has lost them, not the data:
  // the next one is taken (the noise terms are tiny, so a lag would otherwise never recover).
  if (innovation * innovation > kGateSigma * kGateSigma * s && gated_ < kMaxGated) {
    ++gated_;
    return;
  }
  gated_ = 0;
  const Eigen::Vector3d k = Ph / s;
  x_ += k * innovation;
  // Joseph form keeps P symmetric and positive: P = (I - k h') P (I - k h')' + r k k'.
  const Eigen::Matrix3d A = Eigen::Matrix3d::Identity() - k * h.transpose();
  P_ = A * P_ * A.transpose() + std::max(r, kMinVariance) * k * k.transpose();
}

const EdgeTimingEstimate& EdgeTimingKalman::update(const EdgeSample& sample, double t_s) noexcept {
  const EdgeTiming& s = sample.timing;
  if (!initialised_ || !std::isfinite(t_s) || t_s - t_s_ > kMaxGapS || t_s < t_s_ - kMaxGapS) {
    reset(sample.count, t_s);
  }
  propagate(t_s - t_s_);
  t_s_ = std::max(t_s_, t_s);

  const double tick = s.tick_s > 0.0 ? s.tick_s : 0.0;
  const double edge_var = tick * tick / 12.0 + config_.edge_jitter_s * config_.edge_jitter_s;
  const double c = static_cast<double>(sample.count);
  bool new_edge = false;
  if (s.timing && !s.at_rest && std::isfinite(s.since_edge_s) && s.since_edge_s >= 0.0) {
    const double edge_t = t_s - s.since_edge_s;
    new_edge = edge_t > last_edge_t_s_ + 0.5 * tick + 1e-12 || sample.count != last_count_;
    if (new_edge) {
      last_edge_t_s_ = edge_t;
      ++edge_updates_;
      const double speed = std::fabs(x_(1));
      // The newest edge: position c (counting up) or c + 1 (counting down) at t - RUN T.
      const double tau = s.since_edge_s;
      measure(Eigen::Vector3d(1.0, -tau, 0.5 * tau * tau), s.last_edge_up ? c : c + 1.0,
              speed * speed * edge_var);
      if (s.cycle_valid && s.cycle_s > 0.0) {
        // Mean velocity of the last full cycle (4 counts) at the cycle's centre: the board's
        // 4 / (PERIOD T) over the cycle's true length (PERIOD + 4) T.
        const double v = sample.velocity_cps * std::max(s.cycle_s - 4.0 * tick, 0.0) / s.cycle_s;
        const double tau_v = s.since_edge_s + 0.5 * s.cycle_s;
        const double rel = 2.0 * edge_var / (s.cycle_s * s.cycle_s);  // two edge times
        const double jerk_term = std::sqrt(config_.jerk_psd * s.cycle_s) * s.cycle_s / 24.0;
        measure(Eigen::Vector3d(0.0, 1.0, -tau_v), v, v * v * rel + jerk_term * jerk_term);
        if (config_.use_acceleration && s.acceleration_valid && s.qtr1_s > 0.0 && s.qtr5_s > 0.0) {
          const double prev = s.cycle_s - s.qtr1_s + s.qtr5_s;  // the previous full cycle
          if (prev > 0.0) {
            const double dt_c = 0.5 * (s.qtr1_s + s.qtr5_s);  // between the two centres
            // The board's 8 (Q5 - Q1) / (P Pprev T^2 (Q1 + Q5)) with the registers' cycles - 1
            // per quarter undone: P T = c - 4T, Pprev T = prev - 4T, (Q1 + Q5) T = q1 + q5 - 2T.
            const double a = sample.acceleration_cps2 * std::max(s.cycle_s - 4.0 * tick, 0.0) *
                             std::max(prev - 4.0 * tick, 0.0) *
                             std::max(s.qtr1_s + s.qtr5_s - 2.0 * tick, 0.0) /
                             (s.cycle_s * prev * (s.qtr1_s + s.qtr5_s));
            // Q1 and Q5 each span two edge times.
            const double sd = 4.0 / (s.cycle_s * prev) * std::sqrt(4.0 * edge_var) / dt_c;
            const double tau_a = s.since_edge_s + 0.5 * (0.5 * s.cycle_s + s.qtr1_s + 0.5 * prev);
            const double jerk_a = std::sqrt(config_.jerk_psd * (tau_a + dt_c));
            measure(Eigen::Vector3d(0.0, 0.0, 1.0), a, sd * sd + jerk_a * jerk_a);
          }
        }
      }
    }
  }
  if (!s.timing && sample.count != last_count_) {
    // No edge timing (another source): the count itself, uniform over its interval.
    measure(Eigen::Vector3d(1.0, 0.0, 0.0), c + 0.5, 1.0 / 12.0);
    new_edge = true;
  }
  last_count_ = sample.count;
  // Between edges the count bounds the position: count c covers [c, c + 1]. With the newest
  // edge at c (up) or c + 1 (down), RUN T ago, it also bounds the mean velocity since that edge:
  // [0, 1 / RUN T] after an up edge, [-1 / RUN T, 0] after a down edge (the firmware caps its
  // predicted velocity with the same fact).
  if (!new_edge) {
    if (x_(0) < c) {
      measure(Eigen::Vector3d(1.0, 0.0, 0.0), c, kBoundVariance);
      ++bound_updates_;
    } else if (x_(0) > c + 1.0) {
      measure(Eigen::Vector3d(1.0, 0.0, 0.0), c + 1.0, kBoundVariance);
      ++bound_updates_;
    }
    const double tau = s.since_edge_s;
    if (s.timing && std::isfinite(tau) && tau > 1e-4) {
      const Eigen::Vector3d h(0.0, 1.0, -0.5 * tau);  // mean velocity over [t - tau, t]
      const double mean = h.dot(x_);
      const double lo = s.last_edge_up ? 0.0 : -1.0 / tau;
      const double hi = s.last_edge_up ? 1.0 / tau : 0.0;
      const double r = 0.01 / (tau * tau);  // a tenth of the bound's width, squared
      if (mean > hi) {
        measure(h, hi, r);
        ++bound_updates_;
      } else if (mean < lo) {
        measure(h, lo, r);
        ++bound_updates_;
      }
    }
  }
  // Hard limits, and never a non-finite state.
  x_(0) = std::clamp(x_(0), c - 1.0, c + 2.0);
  x_(1) = std::clamp(x_(1), -config_.max_velocity, config_.max_velocity);
  x_(2) = std::clamp(x_(2), -config_.max_acceleration, config_.max_acceleration);
  if (!x_.allFinite() || !P_.allFinite()) reset(sample.count, t_s);
  publish();
  return out_;
}

EdgeTimingEstimate EdgeTimingKalman::predict(double t_s) const noexcept {
  EdgeTimingEstimate e = out_;
  const double dt = t_s - t_s_;
  if (!(dt > 0.0) || dt > kMaxGapS) return e;
  e.position = x_(0) + x_(1) * dt + 0.5 * x_(2) * dt * dt;
  e.velocity = std::clamp(x_(1) + x_(2) * dt, -config_.max_velocity, config_.max_velocity);
  return e;
}

void EdgeTimingKalman::publish() noexcept {
  out_.position = x_(0);
  out_.velocity = x_(1);
  out_.acceleration = x_(2);
  out_.position_sd = std::sqrt(std::max(P_(0, 0), 0.0));
  out_.velocity_sd = std::sqrt(std::max(P_(1, 1), 0.0));
}

}  // namespace petmoco::filter
