// SPDX-License-Identifier: MIT
// Values the controllers exchange and the two small interfaces they need (measurements, robot).
#pragma once

#include <array>
#include <cstdint>
#include <limits>

#include "petmoco/filter/edge_timing_kalman.hpp"
#include "petmoco/kin/forward_kinematics.hpp"
#include "petmoco/kin/pose.hpp"

namespace petmoco::control {

using kin::Vector6;

/// Why the loop stopped (defined in petmoco/control/safety.hpp).
enum class SafetyReason : std::uint8_t;

/// A fault found while a measurement was made (the board's edge-timing velocity against its
/// counts); reason is SafetyReason::kNone (0) when there is none. Units as the reason's.
struct MeasurementFault {
  SafetyReason reason{};
  double value = 0.0;
  double limit = 0.0;
  int string = 0;  ///< 1..6, 0 if not one string's
};

/// A robot-side pose in SI units: the pose of a frame (the TCP) in the robot base frame.
struct RobotPose {
  Eigen::Vector3d p_m = Eigen::Vector3d::Zero();           ///< Position (m), base frame.
  Eigen::Matrix3d rotation = Eigen::Matrix3d::Identity();  ///< R_base_tcp.
};

/// One raw sample of the six string encoders, as a board read gives it.
struct EncoderSample {
  std::int64_t t_ns = 0;  ///< Time of the read (the encoder interface's clock).
  kin::Counts counts{};   ///< Counts relative to each string's offset (kin::StringPlatform).
  /// Count rates (counts/s) from the board's edge timing (4/period); used when rates_valid.
  Vector6 count_rates_cps = Vector6::Zero();
  /// The board's edge-timing acceleration (counts/s^2, from QTR1/QTR5) and predicted velocity
  /// (counts/s, the rate extrapolated over the time since the last edge, RUN), as on the board.
  Vector6 count_accel_cps2 = Vector6::Zero();
  Vector6 predicted_rates_cps = Vector6::Zero();
  bool rates_valid = false;  ///< False: the encoder interface differentiates the lengths.
  /// Time since each channel's last edge (s; the board's RUN field), 0 if unknown. No string
  /// moving at v counts/s goes 1/v without an edge, so |rate| <= 1/run is what the rate can be
  /// now: the plausibility check caps the held edge-timing velocity with it.
  Vector6 count_run_s = Vector6::Zero();
  /// The board's own clock at the snapshot (s; its summed timestamps), 0 if unknown. The
  /// count-rate check integrates counts and rates on it, not on the host's read times.
  double board_time_s = 0.0;
  /// Each string's edge timing (PERIOD, QTR1, QTR5, RUN as durations, and their flags): when and
  /// how precisely the rates above were measured, for the edge-timing estimator; used when
  /// timing_valid.
  std::array<filter::EdgeTiming, kin::kNumStrings> timing{};
  bool timing_valid = false;
};

/// What the 1 kHz encoder interface publishes every cycle (the paper's l_m, l_dot_m through FK and
/// the Jacobian, then the 30-sample moving average).
///
/// Frames and units: T_ring_helmet is the helmet pose in the ring frame {R} (mm); twists are
/// [v (mm/s); omega (rad/s)] in {R}; e_x = [t_ring_helmet (mm); log(R_ring_helmet) (rad)].
struct HeadMeasurement {
  std::int64_t t_ns = 0;       ///< Time of the encoder sample this came from.
  std::uint64_t sequence = 0;  ///< 1, 2, ... per published measurement.
  kin::FkStatus fk_status = kin::FkStatus::kNotConverged;
  int fk_iterations = 0;
  double fk_residual_mm = 0.0;
  double fk_condition = 0.0;
  kin::Pose T_ring_helmet;               ///< Raw FK solution (unfiltered).
  Vector6 lengths_mm = Vector6::Zero();  ///< l_m.
  Vector6 rates_mm_s = Vector6::Zero();  ///< l_dot_m.
  Vector6 twist_raw = Vector6::Zero();   ///< J^-1 l_dot_m, unfiltered.
  Vector6 e_x = Vector6::Zero();         ///< Filtered pose difference (mm, rad).
  Vector6 e_xdot = Vector6::Zero();      ///< Filtered velocity difference (mm/s, rad/s).
  /// Acceleration difference (mm/s^2, rad/s^2) from the edge-timing estimator (J^-1 l_ddot);
  /// zero with the paper's moving average.
  Vector6 e_xddot = Vector6::Zero();
  bool filter_ready = false;  ///< The moving averages hold a full window.
  MeasurementFault fault;     ///< Set by the encoder interface's own checks.
};

/// The latest state reported by the robot controller (one 125 Hz real-time packet).
struct RobotState {
  std::int64_t t_ns = 0;       ///< Arrival time on the host clock.
  std::uint64_t sequence = 0;  ///< Packet count.
  RobotPose tcp;               ///< Actual TCP pose (m) in the base frame.
  /// Actual TCP twist [v (m/s); omega (rad/s)] in the base frame (UR "actual TCP speed", whose
  /// rotational part is the angular velocity).
  Vector6 tcp_twist = Vector6::Zero();
  /// The controller's target TCP twist (UR "target TCP speed": the commanded, ramped twist the
  /// servo follows), when the interface reports it (has_target).
  Vector6 tcp_twist_target = Vector6::Zero();
  bool has_target = false;
  bool ready = false;  ///< Robot running, safety mode normal, program may move.
  /// The controller's own clock (UR `time`, s); NaN if the packet has none. Missed and skipped
  /// packets are counted from it, not from the host's clock.
  double controller_time_s = std::numeric_limits<double>::quiet_NaN();
};

/// A command for the robot. kSpeedl is UR's speedl(xd, a, t); kStop is stopl(a).
struct RobotCommand {
  enum class Kind { kNone, kSpeedl, kStop };
  Kind kind = Kind::kNone;
  Vector6 twist = Vector6::Zero();  ///< TCP twist (m/s, rad/s) in the base frame.
  double acceleration_m_s2 = 0.0;   ///< speedl a / stopl a.
  double time_s = 0.0;              ///< speedl t.
};

/// Where the encoder interface gets its samples (a board client, a simulator, a test fake).
/// Implementations must not allocate, lock or throw in read().
class MeasurementSource {
 public:
  virtual ~MeasurementSource() = default;
  /// Reads one sample. False: no fresh sample (timeout, bad reply); `out` is then unspecified.
  virtual bool read(EncoderSample& out) noexcept = 0;
};

/// The robot as the 125 Hz loop sees it: a stream of states and a command sink.
class RobotIo {
 public:
  virtual ~RobotIo() = default;
  /// Blocks until the next state packet (or timeout_ns). False on timeout or a broken link.
  virtual bool waitForState(RobotState& out, std::int64_t timeout_ns) noexcept = 0;
  /// Sends a command that has passed the safety checks. False if it could not be sent.
  virtual bool send(const RobotCommand& command) noexcept = 0;
};

}  // namespace petmoco::control
