// SPDX-License-Identifier: MIT
// The 125 Hz UR5 loop component: latest measurement + robot state -> safety -> equation 1 ->
// limits -> speedl or stop.
#pragma once

#include <cstdint>

#include "petmoco/control/compensation.hpp"
#include "petmoco/control/plausibility.hpp"
#include "petmoco/control/predictive.hpp"
#include "petmoco/control/safety.hpp"
#include "petmoco/rt/clock.hpp"
#include "petmoco/rt/latest_value.hpp"

namespace petmoco::app {

/// Settings of the UR5 loop.
/// Which law computes the command.
enum class Ur5Controller : std::uint8_t {
  kPaperEquation1,  ///< The paper's equation 1 (control/compensation.hpp).
  kPredictive       ///< The predictive compensator (control/predictive.hpp).
};

struct Ur5LoopConfig {
  Ur5Controller controller = Ur5Controller::kPaperEquation1;
  control::CompensationConfig compensation;
  /// Used with kPredictive; its speedl acceleration and robot period should match the ones below
  /// and the robot's (Ur5Loop copies speedl_acceleration_m_s2 and nominal_period_s into it).
  control::PredictiveConfig predictive;
  control::SafetyConfig safety;
  control::PlausibilityConfig plausibility;
  double speedl_acceleration_m_s2 = 5.0;  ///< speedl a (matches the acceleration clamp).
  double speedl_time_s = 0.032;           ///< speedl t: 4 cycles, so one lost packet is bridged.
  double stop_acceleration_m_s2 = 2.0;    ///< stopl a.
  /// The robot's period (125 Hz): the first cycle's dt and the step of the robot's clock that
  /// counts one packet.
  double nominal_period_s = 0.008;
};

/// Everything one cycle decided (for the CSV log and the tests).
struct Ur5Cycle {
  std::int64_t t_ns = 0;
  std::uint64_t robot_sequence = 0;
  std::uint64_t measurement_sequence = 0;
  std::int64_t measurement_age_ns = 0;
  double clearance_mm = 0.0;
  /// kPredictive: the clearance of the predicted pose (NaN otherwise) and the prediction.
  double predicted_clearance_mm = 0.0;
  double horizon_s = 0.0;
  control::CompensationTerms terms;
  control::RobotCommand command;
  control::SafetyReason reason = control::SafetyReason::kNone;  ///< This cycle's stop, if any.
  /// Robot packets between the previous cycle's and this one's, by the robot's own clock.
  std::uint64_t robot_missed = 0;
};

/// The UR5 control component (paper section 2: it shares the UR5 interface's thread and runs when a
/// robot packet arrives). step() is the pure decision; runOnce() adds the I/O.
class Ur5Loop {
 public:
  explicit Ur5Loop(const Ur5LoopConfig& config = {}) noexcept;

  /// One cycle at time now_ns from the robot state and the newest measurement (nullptr: none).
  /// Order: a stall of the loop (now - previous cycle > the stale limit), a jump of the robot's
  /// clock (packets skipped: the gap must stay within the stale limit too; every skipped packet
  /// is counted in missedPackets()), robot checks, measurement checks, the law (equation 1, or the
  /// predictive compensator whose predicted pose then goes through the same measurement checks:
  /// clearance, range, finiteness), plausibility, finite/speed/acceleration limits. Once any stop
  /// has latched the command is kStop every cycle until operatorClear(). Allocation-free, never
  /// throws.
  const Ur5Cycle& step(const control::RobotState& robot,
                       const control::HeadMeasurement* measurement, std::int64_t now_ns) noexcept;

  /// Waits for a robot packet (timeout_ns), reads the latest measurement, steps at clock.nowNs()
  /// and sends. A timeout or a failed send latches a stop (a stop command is still attempted);
  /// after a timeout last() is that cycle's stop row (reason kRobotStateStale). Returns false on
  /// timeout or a failed send.
  bool runOnce(control::RobotIo& robot, rt::LatestValue<control::HeadMeasurement>& measurements,
               rt::Clock& clock, std::int64_t timeout_ns) noexcept;

  /// Latches an operator stop (Ctrl-C).
  void requestStop(std::int64_t now_ns) noexcept;
  /// Latches a stop the application detected (e.g. kLogFailed), logged like the loop's own.
  void reportStop(const control::SafetyEvent& event) noexcept;
  /// The operator's explicit clear of a latched stop (never called by the library itself):
  /// logs it, forgets the stop, the stall and plausibility history and the last command, so
  /// that motion restarts from rest within the acceleration limit. If the cause persists the
  /// next cycle stops again. Returns false if nothing was latched.
  bool operatorClear(std::int64_t now_ns) noexcept;
  /// Robot packets not seen by any cycle, counted from the robot's clock.
  std::uint64_t missedPackets() const noexcept { return missed_packets_; }

  const Ur5Cycle& last() const noexcept { return cycle_; }
  /// The robot state of the last runOnce() (for the log).
  const control::RobotState& robot() const noexcept { return robot_; }
  control::SafetyMonitor& safety() noexcept { return safety_; }
  const control::SafetyMonitor& safety() const noexcept { return safety_; }
  bool stopped() const noexcept { return safety_.stopped(); }

 private:
  Ur5LoopConfig config_;
  control::SafetyMonitor safety_;
  control::PredictiveCompensator predictor_;
  control::HeadMeasurement predicted_;  ///< the prediction as a measurement, for the checks
  Ur5Cycle cycle_;
  control::HeadMeasurement measurement_;
  bool have_measurement_ = false;
  control::RobotState robot_;
  control::PlausibilityMonitor plausibility_;
  control::RobotCommand previous_command_;
  std::int64_t previous_t_ns_ = -1;
  double previous_robot_time_s_ = 0.0;
  bool have_robot_time_ = false;
  std::uint64_t missed_packets_ = 0;
};

}  // namespace petmoco::app
