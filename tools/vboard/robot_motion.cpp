// SPDX-License-Identifier: MIT
// One robot's motion from its real-time packets (see robot_motion.hpp).
#include "robot_motion.hpp"

#include <algorithm>
#include <cmath>

namespace petmoco::vboard {
namespace {

/// The cubic Hermite basis at u in [0, 1] and its derivative (per unit of u).
struct Hermite {
  double h00, h10, h01, h11;  // value
  double d00, d10, d01, d11;  // derivative
  explicit Hermite(double u) noexcept {
    const double u2 = u * u, u3 = u2 * u;
    h00 = 2.0 * u3 - 3.0 * u2 + 1.0;
    h10 = u3 - 2.0 * u2 + u;
    h01 = -2.0 * u3 + 3.0 * u2;
    h11 = u3 - u2;
    d00 = 6.0 * u2 - 6.0 * u;
    d10 = 3.0 * u2 - 4.0 * u + 1.0;
    d01 = -6.0 * u2 + 6.0 * u;
    d11 = 3.0 * u2 - 2.0 * u;
  }
};

}  // namespace

bool RobotMotion::add(double wall_s, double time_s, const Eigen::Isometry3d& T,
                      const kin::Vector6& twist) {
  if (!history_.empty() && !(time_s > history_.back().time_s)) return false;
  Sample x;
  x.time_s = time_s;
  x.offset_s = wall_s - time_s;
  x.T = T;
  x.twist = twist;
  const bool first = history_.empty();
  history_.push_back(x);
  while (history_.size() > 2 && history_.front().time_s < time_s - 1.0) history_.pop_front();
  if (first) offset_s_ = x.offset_s;
  return true;
}

double RobotMotion::smallestOffset() const noexcept {
  double m = history_.back().offset_s;
  for (const Sample& h : history_) m = std::min(m, h.offset_s);
  return m;
}

void RobotMotion::advance(double wall_s) noexcept {
  if (history_.empty()) return;
  const double target = smallestOffset();
  if (!advanced_) {
    offset_s_ = target;
    advanced_ = true;
  } else {
    const double step = kOffsetSlew * std::max(0.0, wall_s - last_wall_s_);
    offset_s_ += std::clamp(target - offset_s_, -step, step);
  }
  last_wall_s_ = wall_s;
}

double ShownTime::step(double dt_s, double reach_s) noexcept {
  const double brake = std::clamp((reach_s + lead_s_) / kBrakeS, 0.0, 1.0);
  const double catch_up = 1.0 + std::min(kCatchUp, lag_s_ / kCatchUpS);
  const double target = std::min(brake, catch_up);
  const double slew = kRateSlew * dt_s;
  rate_ += std::clamp(target - rate_, -slew, slew);
  lag_s_ = std::max(0.0, lag_s_ + (1.0 - rate_) * dt_s);
  return lag_s_;
}

void RobotMotion::at(double wall_s, double lag_s, Eigen::Isometry3d& T_out,
                     kin::Vector6& twist_out) const {
  if (history_.empty()) {
    T_out.setIdentity();
    twist_out.setZero();
    return;
  }
  const double t = sourceTime(wall_s, lag_s);  // on the controller's clock
  if (t <= history_.front().time_s) {          // before the first packet (the start): held still
    T_out = history_.front().T;
    twist_out.setZero();
    return;
  }
  auto it = std::upper_bound(history_.begin(), history_.end(), t,
                             [](double v, const Sample& h) { return v < h.time_s; });
  const auto i = static_cast<std::size_t>(it - history_.begin()) - 1;
  const Sample& s = history_[i];
  if (i + 1 < history_.size()) {
    // Between two packets: the cubic Hermite curve through both poses and twists (exact for a
    // constant acceleration; the rotation as a rotation vector from the first packet's).
    const Sample& n = history_[i + 1];
    const double h = n.time_s - s.time_s;
    const Hermite b((t - s.time_s) / h);
    const Eigen::Vector3d p0 = s.T.translation(), p1 = n.T.translation();
    const Eigen::Vector3d v0 = s.twist.head<3>(), v1 = n.twist.head<3>();
    const Eigen::Vector3d r1 = kin::logSo3(n.T.linear() * s.T.linear().transpose());
    const Eigen::Vector3d w0 = s.twist.tail<3>(), w1 = n.twist.tail<3>();
    T_out = s.T;
    T_out.translation() = b.h00 * p0 + b.h10 * h * v0 + b.h01 * p1 + b.h11 * h * v1;
    const Eigen::Vector3d r = b.h10 * h * w0 + b.h01 * r1 + b.h11 * h * w1;
    T_out.linear() = kin::expSo3(r) * s.T.linear();
    twist_out.head<3>() = (b.d00 * p0 + b.d10 * h * v0 + b.d01 * p1 + b.d11 * h * v1) / h;
    twist_out.tail<3>() = (b.d10 * h * w0 + b.d01 * r1 + b.d11 * h * w1) / h;
    return;
  }
  // Past the newest packet (it is late): moved on with its twist and the twist's rate of change
  // from the previous packet (held for one 8 ms period at most, then constant speed).
  const double dt = std::clamp(t - s.time_s, 0.0, kMaxExtrapolationS);
  kin::Vector6 accel = kin::Vector6::Zero();
  double dt_a = 0.0;
  if (i > 0) {
    const Sample& p = history_[i - 1];
    accel = (s.twist - p.twist) / (s.time_s - p.time_s);
    dt_a = std::min(dt, 0.008);
  }
  const kin::Vector6 moved = dt * s.twist + accel * (dt_a * (dt - 0.5 * dt_a));
  T_out = s.T;
  T_out.translation() += moved.head<3>();
  T_out.linear() = kin::expSo3(moved.tail<3>()) * s.T.linear();
  twist_out = s.twist + dt_a * accel;
}

}  // namespace petmoco::vboard
