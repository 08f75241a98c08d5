// SPDX-License-Identifier: MIT
// Plausibility monitors: the measurement against physics, against the board's own velocity, and
// against the robot's own motion and the commands sent. A fault is a stop the safety monitor
// latches (docs/safety.md, "Plausibility").
#pragma once

#include <array>
#include <cstdint>

#include "petmoco/control/compensation.hpp"
#include "petmoco/control/io.hpp"
#include "petmoco/control/safety.hpp"
#include "petmoco/kin/string_platform.hpp"

namespace petmoco::control {

/// Limits of the 125 Hz plausibility monitor. Speeds are bounds on physics, well above what
/// happens (head <= 0.35 m/s and 70 deg/s in the paper's data; ring <= the command limits).
struct PlausibilityConfig {
  /// String lengths accepted (mm), per string. The defaults accept any physical length;
  /// stringLengthLimits() narrows them to the geometry's working envelope.
  Vector6 min_length_mm = Vector6::Constant(0.0);
  Vector6 max_length_mm = Vector6::Constant(5000.0);
  /// Largest string rate (mm/s): head (0.35 m/s) plus ring (0.5 m/s) plus rotation about a
  /// 150 mm lever (0.2 + 0.2 m/s), rounded up.
  double max_string_rate_mm_s = 1500.0;
  /// The head motion that the measurement and the ring's own motion imply (x_dot_d of eq. 1):
  /// twice the paper's largest head speeds (0.35 m/s, 70 deg/s). Held this many cycles in a row
  /// before it stops (the 30-sample filter lags the robot's state by about 15 ms).
  double max_head_speed_m_s = 0.7;
  double max_head_rot_speed_rad_s = 2.5;
  int head_motion_cycles = 3;
  /// Frozen measurement: every string length bit-identical while the ring travelled this far
  /// (mm). A head cannot follow the ring to one count (1/60 mm) over 5 mm.
  double frozen_travel_mm = 5.0;
  /// The robot follows the commands: |v_measured - v_commanded| within tolerance + rel |v_cmd|
  /// (and the rotational counterpart); a miss for this many cycles in a row stops. 25 cycles
  /// (200 ms) is well past the command-to-motion lag (16 ms) and the speedl ramps.
  double follow_tolerance_m_s = 0.05;
  double follow_tolerance_rad_s = 0.2;
  double follow_tolerance_rel = 0.5;
  int follow_cycles = 25;
};

/// Per-string length limits from the geometry: its working-envelope range widened by margin_mm
/// on each side (the pose limits of SafetyConfig reach beyond the envelope grid), floored at 0.
void stringLengthLimits(const kin::StringPlatform& platform, double margin_mm,
                        PlausibilityConfig& config) noexcept;

/// The 125 Hz monitor. Allocation-free, never throws.
class PlausibilityMonitor {
 public:
  explicit PlausibilityMonitor(const PlausibilityConfig& config = {}) noexcept : config_(config) {}

  /// One cycle with the newest measurement, the robot state, this cycle's equation-1 terms and
  /// the command sent in the previous cycle. Returns kNone or the stop (value, limit, string).
  MeasurementFault check(const HeadMeasurement& measurement, const RobotState& robot,
                         const CompensationTerms& terms,
                         const RobotCommand& previous_command) noexcept;
  /// Forgets the history (after the operator's clear).
  void reset() noexcept;
  const PlausibilityConfig& config() const noexcept { return config_; }

 private:
  PlausibilityConfig config_;
  Vector6 frozen_lengths_ = Vector6::Constant(-1.0);
  Eigen::Vector3d previous_tcp_m_ = Eigen::Vector3d::Zero();
  bool have_tcp_ = false;
  double frozen_travel_mm_ = 0.0;
  int head_motion_run_ = 0;
  int follow_run_ = 0;
};

/// Settings of the 1 kHz check of the board's edge-timing velocity against its counts.
/// The velocity is four counts over the time of the last four edges, so its integral trails the
/// count by about two counts whatever the speed or acceleration; between edges it holds its last
/// value, which the check caps at 1/RUN (EncoderSample::count_run_s: a string at v counts/s has
/// an edge within 1/v), so that a string slowing to a stop is not taken for stuck counts; and a
/// reversal reads 0 for the four counts after it while the four before it were averaged on the
/// way in. Over `window` samples the two must agree to within tolerance_counts + tolerance_rel
/// |sum of count changes|. A reversal (8) plus the trail (2) plus the rounding of the count at
/// both ends of the window make about 12 counts; the firmware model driven through turning points
/// needs up to 13.5 counts at 7 m/s^2 and 14.9 at 12.6 m/s^2 (it grows with the acceleration of
/// the turn; tests/host/app/count_rate_firmware_test.cpp), so 16 counts (0.27 mm of a
/// 60 counts/mm string) is the default.
///
/// The trapezoid integrates the velocity between two samples; over a longer interval the string
/// can change its speed unseen (a turn in the middle of it is missed by up to a h² / 4), so an
/// interval longer than max_interval_s restarts the window instead of being checked: with the
/// 12.6 m/s² of the tolerance above (756 000 counts/s² at 60 counts/mm), a h² / 4 reaches the
/// 16 counts at h = 9.2 ms. A host stalled that long is the stall monitors' case (stale
/// measurement, loop stalled), not a disagreement of the board's counts with its velocity.
struct CountRateConfig {
  int window = 30;
  double tolerance_counts = 16.0;
  double tolerance_rel = 0.25;
  double max_interval_s = 0.009;
};

/// The 1 kHz count-versus-velocity check of every string. Allocation-free, never throws.
class CountRateMonitor {
 public:
  static constexpr int kMaxWindow = 256;
  explicit CountRateMonitor(const CountRateConfig& config = {}) noexcept;

  /// One sample (with rates_valid; others restart the window). The interval between two samples
  /// is the board's own time when both carry it (board_time_s), else the host's; a board
  /// interval 0.5 ms shorter than the host's (a reply lost after its snapshot), or one longer than
  /// max_interval_s, restarts the window. Returns kNone or kCountRateMismatch with the disagreement
  /// (counts), its limit and the string.
  MeasurementFault update(const EncoderSample& sample) noexcept;
  void reset() noexcept;

 private:
  CountRateConfig config_;
  int window_;
  EncoderSample previous_;
  bool have_previous_ = false;
  // Per interval and string: count change and integrated rate (counts), in a ring of `window_`.
  std::array<std::array<double, kin::kNumStrings>, kMaxWindow> d_counts_{};
  std::array<std::array<double, kin::kNumStrings>, kMaxWindow> d_rate_{};
  std::array<double, kin::kNumStrings> sum_counts_{};
  std::array<double, kin::kNumStrings> sum_rate_{};
  int head_ = 0;
  int filled_ = 0;
};

}  // namespace petmoco::control
