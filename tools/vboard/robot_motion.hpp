// SPDX-License-Identifier: MIT
// One robot's recent real-time packets and its TCP pose at an instant of wall time, for the
// virtual board's strings (robot_lines.hpp), and the instant the strings show. Sockets are not part
// of it: the packets are handed in with the wall time at which they arrived, so that tests can
// drive it in simulated time.
#pragma once

#include <Eigen/Geometry>
#include <cstdint>
#include <deque>

#include "petmoco/kin/pose.hpp"

namespace petmoco::vboard {

/// A robot's motion from its packets. A packet reports the TCP pose and twist at the
/// controller's time; the controller's clock is mapped to wall time by the smallest
/// receive-minus-controller time of the last second (a packet cannot arrive before it was sent),
/// and the pose for wall time w is the robot's at controller time w - offset - delay_s: with a
/// delay of one packet period plus the usual lateness, the packets on both sides of that instant
/// have arrived and the pose is interpolated between them (cubic Hermite through both packets'
/// poses and twists), so it never has to be corrected when a newer packet arrives. Past the
/// newest packet (a late packet) it is extrapolated with the reported twist and its rate of
/// change (held for one 8 ms period, at most 50 ms in all). The offset in use follows the
/// smallest one at a bounded rate (kOffsetSlew), so that a change of it bends the time mapping
/// instead of making the strings jump.
class RobotMotion {
 public:
  /// How fast the offset in use follows the smallest one (seconds per second of wall time).
  static constexpr double kOffsetSlew = 0.05;
  /// Extrapolation past the newest packet stops here (the robot's pose is then held).
  static constexpr double kMaxExtrapolationS = 0.05;

  explicit RobotMotion(double delay_s) noexcept : delay_s_(delay_s) {}

  /// A packet: controller time, TCP pose (base frame, m) and twist (m/s, rad/s), and the wall
  /// time at which it arrived. Returns false (and ignores it) if it is not newer than the last.
  bool add(double wall_s, double time_s, const Eigen::Isometry3d& T, const kin::Vector6& twist);
  bool empty() const noexcept { return history_.empty(); }
  /// The controller time whose pose is shown at wall time `wall_s` (with the offset in use), the
  /// strings running `lag_s` further behind (ShownTime).
  double sourceTime(double wall_s, double lag_s = 0.0) const noexcept {
    return wall_s - offset_s_ - delay_s_ - lag_s;
  }
  /// How far the packets reach past sourceTime(wall_s, lag_s) (negative: it lies past the newest
  /// packet, and the pose there is extrapolated).
  double reach(double wall_s, double lag_s = 0.0) const noexcept {
    return history_.empty() ? 0.0 : history_.back().time_s - sourceTime(wall_s, lag_s);
  }
  /// Moves the offset in use towards the smallest offset for a knot at `wall_s` (call once per
  /// knot, in increasing wall time, before reach() and at()).
  void advance(double wall_s) noexcept;
  /// The TCP pose and twist (per second of controller time) shown at `wall_s` with `lag_s`
  /// (empty(): identity and zero).
  void at(double wall_s, double lag_s, Eigen::Isometry3d& T_out, kin::Vector6& twist_out) const;

  double delay() const noexcept { return delay_s_; }
  double offset() const noexcept { return offset_s_; }

 private:
  struct Sample {
    double time_s = 0.0;    ///< controller time
    double offset_s = 0.0;  ///< wall time of receipt minus controller time
    Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
    kin::Vector6 twist = kin::Vector6::Zero();
  };
  double smallestOffset() const noexcept;
  double delay_s_;
  std::deque<Sample> history_;  ///< oldest first, the last second
  double offset_s_ = 0.0;       ///< the offset in use
  double last_wall_s_ = 0.0;    ///< the knot of the last advance()
  bool advanced_ = false;
};

/// How far the shown instant runs behind RobotMotion's nominal one: a packet later than the
/// delay would leave the strings past the newest packet, and the next packet would then move them
/// (the board's edge-timing velocity and its counts would disagree). Instead the shown instant
/// slows down as it nears the limit of lead_s past the newest packet (its rate falls with the
/// reach below kBrakeS from there), and
/// catches up afterwards at most kCatchUp faster than wall time; the rate changes by at most
/// kRateSlew per second, so the strings' speed changes smoothly. The strings then show the robots
/// later, never elsewhere.
class ShownTime {
 public:
  static constexpr double kBrakeS = 0.002;    ///< the slowing starts this far before the limit
  static constexpr double kCatchUp = 0.2;     ///< at most 20 % faster than wall time
  static constexpr double kCatchUpS = 0.1;    ///< lag caught up with this time constant
  static constexpr double kRateSlew = 100.0;  ///< rate change per second (0 to 1 in 10 ms)

  /// `lead_s`: how far the shown instant may run past the newest packet (extrapolated).
  explicit ShownTime(double lead_s = 0.0) noexcept : lead_s_(lead_s) {}
  /// One knot `dt_s` after the previous one; `reach_s`: the smallest RobotMotion::reach() of the
  /// robots at this knot with the lag before it. Returns the new lag.
  double step(double dt_s, double reach_s) noexcept;
  double lag() const noexcept { return lag_s_; }
  /// Seconds of controller time shown per second of board time (1 when not lagging).
  double rate() const noexcept { return rate_; }

 private:
  double lead_s_;
  double lag_s_ = 0.0;
  double rate_ = 1.0;
};

}  // namespace petmoco::vboard
