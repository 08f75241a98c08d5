// SPDX-License-Identifier: MIT
// Safety monitors of the compensation loop: stale measurement, FK status, clearance, TCP limits.
// Every stop is a value (reason + the offending value and its limit) and is logged.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>

#include "petmoco/control/io.hpp"

namespace petmoco::control {

/// Why the loop stopped (or warned). Stops latch until the operator's clear() (docs/safety.md).
enum class SafetyReason : std::uint8_t {
  kNone,
  // Stops.
  kOperatorStop,          ///< Ctrl-C or an explicit stop request.
  kNoMeasurement,         ///< No measurement has been published yet.
  kStaleMeasurement,      ///< Newest measurement older than max_measurement_age_ns.
  kFkNotConverged,        ///< Forward kinematics did not converge.
  kFkNearSingular,        ///< FK converged at an ill-conditioned pose.
  kFkImplausible,         ///< FK converged to a mirror branch or jumped.
  kPoseOutOfRange,        ///< |t| or the angle of e_x beyond the plausible envelope.
  kNonFiniteMeasurement,  ///< NaN or infinity in the filtered e_x or e_x_dot.
  kClearance,             ///< Helmet-to-bore clearance below the stop threshold.
  kRobotNotReady,         ///< Robot reports not running / protective or emergency stop.
  kRobotStateStale,       ///< No robot packet within max_robot_gap_ns.
  kTcpSpeed,              ///< Measured TCP speed beyond stop_speed_factor x the limit.
  kNonFiniteCommand,      ///< The controller produced NaN or infinity.
  kSendFailed,            ///< The command could not be sent.
  kLoopStall,             ///< The loop did not run for longer than the stale limit (host stall).
  kRobotTimeJump,         ///< The robot's own clock advanced more than the stale limit between
                          ///< two cycles: packets were skipped.
  kLogFailed,             ///< The run's log could not be written (value: rows lost).
  // Plausibility (docs/safety.md): the measurement against physics and the robot's own motion.
  kStringLengthOutOfRange,  ///< A string length outside its physical range.
  kStringRateOutOfRange,    ///< A string rate beyond the physical limit.
  kCountRateMismatch,       ///< The board's edge-timing velocity disagrees with the counts.
  kImplausibleHeadMotion,   ///< Measurement + ring motion imply a head faster than a head moves.
  kMeasurementFrozen,       ///< Every string length frozen while the ring moved.
  kRobotNotFollowing,       ///< The robot's measured TCP speed does not follow the commands.
  // Warnings and notes (logged on entry, do not stop).
  kClearanceWarning,     ///< Clearance below the warning threshold.
  kSpeedLimited,         ///< Commanded TCP speed clamped to the limit.
  kAccelerationLimited,  ///< Commanded TCP acceleration clamped to the limit.
  kOperatorClear,        ///< The operator cleared a latched stop (value: the stop's reason).
};

/// Short name ("stale measurement", ...).
const char* toString(SafetyReason reason) noexcept;
/// True for the reasons that stop the loop.
bool isStop(SafetyReason reason) noexcept;

/// One logged stop or warning: when, why, the value that tripped it and the limit (units in
/// docs/control.md: ms for ages, mm for distances, deg for angles, m/s and rad/s for speeds).
struct SafetyEvent {
  std::int64_t t_ns = 0;
  SafetyReason reason = SafetyReason::kNone;
  double value = 0.0;
  double limit = 0.0;
};

/// Fixed-capacity FIFO of events: push() never allocates; when full, the newest events are
/// dropped and counted (the first stop is also kept in SafetyMonitor::firstStop()).
class EventLog {
 public:
  static constexpr std::size_t kCapacity = 256;
  void push(const SafetyEvent& event) noexcept;
  /// Removes the oldest event into `out`; false if empty.
  bool pop(SafetyEvent& out) noexcept;
  std::size_t size() const noexcept { return size_; }
  std::uint64_t dropped() const noexcept { return dropped_; }

 private:
  std::array<SafetyEvent, kCapacity> events_{};
  std::size_t head_ = 0;
  std::size_t size_ = 0;
  std::uint64_t dropped_ = 0;
};

/// The helmet's widest cross-section (an ellipse in the helmet frame's x-y plane at z = plane_z)
/// against the ring bore (a cylinder of radius bore_radius about the ring z axis).
struct ClearanceConfig {
  double bore_radius_mm = 150.0;    ///< 300 mm bore (docs/kinematics.md).
  double helmet_semi_x_mm = 131.5;  ///< 263 x 215 mm helmet.
  double helmet_semi_y_mm = 107.5;
  double helmet_plane_z_mm = 0.0;  ///< Height of the widest section in the helmet frame.
  double warning_mm = 8.0;         ///< Warn below this clearance.
  double stop_mm = 3.0;            ///< Stop below this clearance.
};

/// Number of points at which the ellipse is sampled (every 3 deg of the parameter angle: the
/// sampled maximum radius is within 0.05 mm of the true one for the default helmet).
inline constexpr int kClearanceSamples = 120;

/// Smallest radial clearance (mm) between the helmet ellipse at `T_ring_helmet` and the bore;
/// negative if the ellipse crosses the bore. Allocation-free.
double boreClearanceMm(const kin::Pose& T_ring_helmet, const ClearanceConfig& config) noexcept;

/// Limits of the safety monitor.
struct SafetyConfig {
  /// The stale limit: the newest measurement older than this stops, and so does a stall of the
  /// loop or a jump of the robot's clock longer than this. 40 ms: at the paper's fastest head
  /// (0.35 m/s) 14 mm of unmeasured motion, inside the 15.5 mm between the nominal clearance and
  /// its stop; 2.7 times the loop's 99.9th-percentile gap on a loaded host (docs/safety.md,
  /// section 4, with the measurements).
  std::int64_t max_measurement_age_ns = 40'000'000;
  std::int64_t max_robot_gap_ns = 50'000'000;  ///< About 6 missed 125 Hz packets.
  double max_offset_mm = 40.0;   ///< Plausible |t_ring_helmet| (strings reach about +-60 mm).
  double max_offset_deg = 25.0;  ///< Plausible rotation angle of the helmet in the ring.
  bool stop_on_near_singular = true;
  ClearanceConfig clearance;
  double max_tcp_speed_m_s = 0.5;          ///< Commanded |v| clamp (head speeds <= 0.35 m/s).
  double max_tcp_rot_speed_rad_s = 1.5;    ///< Commanded |omega| clamp (head <= 70 deg/s).
  double max_tcp_accel_m_s2 = 5.0;         ///< Commanded |dv/dt| clamp.
  double max_tcp_rot_accel_rad_s2 = 20.0;  ///< Commanded |domega/dt| clamp.
  double stop_speed_factor = 1.5;  ///< Stop if the measured TCP speed exceeds this x the limit.
};

/// The safety checks of one 125 Hz cycle. Stops latch: after the first stop every later cycle
/// also stops until the operator's clear(). All member functions are allocation-free and never
/// throw.
class SafetyMonitor {
 public:
  explicit SafetyMonitor(const SafetyConfig& config = {}) noexcept : config_(config) {}

  /// Checks a measurement at time `now_ns` (nullptr: none yet). Returns the stop reason or kNone;
  /// logs clearance warnings. `clearance_mm` receives the clearance when computed (else NaN).
  SafetyReason checkMeasurement(const HeadMeasurement* measurement, std::int64_t now_ns,
                                double& clearance_mm) noexcept;
  /// Checks a robot state (readiness, packet gap, measured speed).
  SafetyReason checkRobot(const RobotState& robot, std::int64_t now_ns) noexcept;
  /// Checks and limits a commanded TCP twist (m/s, rad/s) issued dt_s after the previous one:
  /// non-finite -> kNonFiniteCommand; speed clamped, then acceleration relative to the previous
  /// command clamped (both logged as warnings on entry). Returns the stop reason or kNone.
  SafetyReason limitCommand(Vector6& twist, double dt_s, std::int64_t now_ns) noexcept;

  /// Latches a stop (the first one is kept) and logs it. Warnings are only logged.
  void report(const SafetyEvent& event) noexcept;
  bool stopped() const noexcept { return first_stop_.reason != SafetyReason::kNone; }
  const SafetyEvent& firstStop() const noexcept { return first_stop_; }
  /// The operator's clear of a latched stop: logs kOperatorClear (value = the cleared reason as
  /// an integer) and forgets the stop and the command history, so that motion starts again from
  /// rest within the acceleration limit. Nothing in the library calls it; an application calls it
  /// only on an explicit operator action (petmoco-track: the documented `clear` command).
  /// Returns false (and does nothing) if no stop is latched.
  bool clear(std::int64_t now_ns) noexcept;
  /// Clears without logging (a fresh start; tests).
  void reset() noexcept;
  /// Forget the previous command (the robot is known to be at rest).
  void setPreviousCommand(const Vector6& twist) noexcept { previous_command_ = twist; }

  EventLog& log() noexcept { return log_; }
  const SafetyConfig& config() const noexcept { return config_; }
  std::uint64_t speedLimitedCycles() const noexcept { return speed_limited_cycles_; }
  std::uint64_t accelerationLimitedCycles() const noexcept { return accel_limited_cycles_; }

 private:
  SafetyReason stop(std::int64_t t_ns, SafetyReason reason, double value, double limit) noexcept;
  SafetyConfig config_;
  EventLog log_;
  SafetyEvent first_stop_;
  Vector6 previous_command_ = Vector6::Zero();
  bool clearance_warning_ = false;
  bool speed_limited_ = false;
  bool accel_limited_ = false;
  std::uint64_t speed_limited_cycles_ = 0;
  std::uint64_t accel_limited_cycles_ = 0;
};

}  // namespace petmoco::control
