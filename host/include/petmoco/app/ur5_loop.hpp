// SPDX-License-Identifier: MIT
// The 125 Hz UR5 loop component: latest measurement + robot state -> safety -> equation 1 ->
// limits -> speedl or stop.
#pragma once

#include <cstdint>

#include "petmoco/control/compensation.hpp"
#include "petmoco/control/safety.hpp"
#include "petmoco/rt/clock.hpp"
#include "petmoco/rt/latest_value.hpp"

namespace petmoco::app {

/// Settings of the UR5 loop.
struct Ur5LoopConfig {
  control::CompensationConfig compensation;
  control::SafetyConfig safety;
  double speedl_acceleration_m_s2 = 5.0;  ///< speedl a (matches the acceleration clamp).
  double speedl_time_s = 0.032;           ///< speedl t: 4 cycles, so one lost packet is bridged.
  double stop_acceleration_m_s2 = 2.0;    ///< stopl a.
  double nominal_period_s = 0.008;        ///< 125 Hz; used for the first cycle's dt.
};

/// Everything one cycle decided (for the CSV log and the tests).
struct Ur5Cycle {
  std::int64_t t_ns = 0;
  std::uint64_t robot_sequence = 0;
  std::uint64_t measurement_sequence = 0;
  std::int64_t measurement_age_ns = 0;
  double clearance_mm = 0.0;
  control::CompensationTerms terms;
  control::RobotCommand command;
  control::SafetyReason reason = control::SafetyReason::kNone;  ///< This cycle's stop, if any.
};

/// The UR5 control component (paper section 2: it shares the UR5 interface's thread and runs when a
/// robot packet arrives). step() is the pure decision; runOnce() adds the I/O.
class Ur5Loop {
 public:
  explicit Ur5Loop(const Ur5LoopConfig& config = {}) noexcept;

  /// One cycle at time now_ns from the robot state and the newest measurement (nullptr: none).
  /// Order: robot checks, measurement checks, equation 1, finite/speed/acceleration limits.
  /// Once any stop has latched the command is kStop every cycle. Allocation-free, never throws.
  const Ur5Cycle& step(const control::RobotState& robot,
                       const control::HeadMeasurement* measurement, std::int64_t now_ns) noexcept;

  /// Waits for a robot packet (timeout_ns), reads the latest measurement, steps at clock.nowNs()
  /// and sends. A timeout or a failed send latches a stop (a stop command is still attempted).
  /// Returns false on timeout or a failed send.
  bool runOnce(control::RobotIo& robot, rt::LatestValue<control::HeadMeasurement>& measurements,
               rt::Clock& clock, std::int64_t timeout_ns) noexcept;

  /// Latches an operator stop (Ctrl-C).
  void requestStop(std::int64_t now_ns) noexcept;

  const Ur5Cycle& last() const noexcept { return cycle_; }
  /// The robot state of the last runOnce() (for the log).
  const control::RobotState& robot() const noexcept { return robot_; }
  control::SafetyMonitor& safety() noexcept { return safety_; }
  const control::SafetyMonitor& safety() const noexcept { return safety_; }
  bool stopped() const noexcept { return safety_.stopped(); }

 private:
  Ur5LoopConfig config_;
  control::SafetyMonitor safety_;
  Ur5Cycle cycle_;
  control::HeadMeasurement measurement_;
  bool have_measurement_ = false;
  control::RobotState robot_;
  std::int64_t previous_t_ns_ = -1;
};

}  // namespace petmoco::app
