// SPDX-License-Identifier: MIT
// EdgeTimingKalman: a per-encoder Kalman filter (position, velocity, acceleration) that fuses the
// count, the time and position of the newest edge, the edge-timing velocity of the last full
// cycle and the acceleration from QTR1/QTR5, each at the time it refers to, with noise terms from
// the timing quantisation. Output at the sample time, in counts: no averaging delay.
#pragma once

#include <Eigen/Core>
#include <cstdint>

namespace petmoco::filter {

/// When and how precisely the board's edge-timing registers say the encoder moved: PERIOD, QTR1,
/// QTR5 and RUN turned into durations, and their flags (the board layer does that).
struct EdgeTiming {
  bool timing = false;  ///< The fields below are present.
  double tick_s = 0.0;  ///< Timing clock period T (1/49.152 MHz on the board).
  /// Duration of the last full cycle (the last 4 edges), (PERIOD + 4) T: each quarter holds its
  /// cycles - 1 (docs/registers.md).
  double cycle_s = 0.0;
  double qtr1_s = 0.0;        ///< Newest quarter (QTR1 + 1) T.
  double qtr5_s = 0.0;        ///< Quarter four edges earlier (QTR5 + 1) T.
  double since_edge_s = 0.0;  ///< Time since the newest edge, RUN T.
  bool positive = false;      ///< Direction of the newest edge (PERIOD [30]).
  bool last_edge_up = false;  ///< Direction of the last legal edge (RUN [30]).
  /// The last cycle is 4 edges of one direction: no overflow, no direction change (PERIOD [29]
  /// and QTR5's direction), no illegal edge, not partial.
  bool cycle_valid = false;
  /// QTR1 and QTR5 are the same edge type in the same direction, so the previous cycle is valid
  /// too and the acceleration can be formed.
  bool acceleration_valid = false;
  /// No edge for longer than the counter holds (RUN [31]): the encoder is at rest.
  bool at_rest = false;
};

/// One encoder's sample as the estimator takes it: the count, the board's velocity and
/// acceleration as the stock dVRK host decodes them (board::EncoderVelocity: 4/(PERIOD T) and
/// 8(Q5 - Q1)/(P Pprev T^2 (Q1 + Q5))), and the timing that says when they apply.
struct EdgeSample {
  std::int32_t count = 0;          ///< Position (counts).
  double velocity_cps = 0.0;       ///< The board's velocity; used when timing.cycle_valid.
  double acceleration_cps2 = 0.0;  ///< The board's acceleration; used when acceleration_valid.
  EdgeTiming timing;
};

/// Parameters. The defaults are for the string encoders (60 counts/mm) and head motion.
struct EdgeTimingKalmanConfig {
  /// Spectral density of the white jerk that drives the constant-acceleration model,
  /// counts^2/s^5. 2e10 ~ a jerk of 10 m/s^3 (head motion: accelerations of 0.8 m/s^2 SD at
  /// 2 Hz) correlated over 0.05 s, at 60 counts/mm. See docs/filters.md.
  double jerk_psd = 2.0e10;
  /// Edge-time uncertainty besides the tick quantisation (encoder line spacing, jitter), s.
  double edge_jitter_s = 0.0;
  /// Initial standard deviations of velocity (counts/s) and acceleration (counts/s^2).
  double initial_velocity_sd = 3000.0;
  double initial_acceleration_sd = 60000.0;
  /// Use the firmware's acceleration (QTR1/QTR5) as a measurement.
  bool use_acceleration = true;
  /// Largest |velocity| (counts/s) and |acceleration| (counts/s^2) the state may hold: the
  /// estimate is clamped there (the head limits, 0.35 m/s and ~20 m/s^2, with margin).
  double max_velocity = 60000.0;
  double max_acceleration = 3.0e6;
};

/// The filter's output, in counts (continuous position: count c covers [c, c + 1)).
struct EdgeTimingEstimate {
  double position = 0.0;
  double velocity = 0.0;
  double acceleration = 0.0;
  double position_sd = 0.0;
  double velocity_sd = 0.0;
};

/// The per-encoder filter. Allocation-free, never throws; every output is finite.
///
/// Measurements (each only when new, i.e. when an edge happened since the previous sample):
/// - the newest edge: position c (edge up) or c + 1 (edge down) at t - RUN T, variance from
///   the edge-time quantisation times the speed;
/// - the board's velocity, the last full cycle's mean velocity, at the cycle's centre,
///   t - RUN T - cycle_s / 2 (H = [0, 1, -tau]), rescaled by PERIOD / (PERIOD + 4) (the stock
///   decode divides 4 counts by PERIOD T, the cycle lasted (PERIOD + 4) T); variance from the
///   quantisation of the cycle's two edge times;
/// - the board's acceleration (QTR1/QTR5) at the midpoint of the two cycles' centres; variance
///   from the quantisation of Q1 and Q5.
/// Between edges the count bounds the position to [c, c + 1]: an estimate outside is pulled to
/// the bound (a pseudo-measurement), which also brings the velocity down when the encoder stops.
class EdgeTimingKalman {
 public:
  explicit EdgeTimingKalman(const EdgeTimingKalmanConfig& config = {}) noexcept;

  /// Starts at `count` (at rest) at time t_s.
  void reset(std::int32_t count, double t_s) noexcept;
  /// One sample taken at time t_s (seconds, any epoch, increasing).
  const EdgeTimingEstimate& update(const EdgeSample& sample, double t_s) noexcept;
  /// The state extrapolated to t_s (constant acceleration), without changing the filter.
  EdgeTimingEstimate predict(double t_s) const noexcept;

  const EdgeTimingEstimate& estimate() const noexcept { return out_; }
  bool initialised() const noexcept { return initialised_; }
  std::uint64_t edgeUpdates() const noexcept { return edge_updates_; }
  std::uint64_t boundUpdates() const noexcept { return bound_updates_; }

 private:
  void propagate(double dt) noexcept;
  void measure(const Eigen::Vector3d& h, double z, double r) noexcept;
  void publish() noexcept;

  EdgeTimingKalmanConfig config_;
  Eigen::Vector3d x_ = Eigen::Vector3d::Zero();  // position, velocity, acceleration
  Eigen::Matrix3d P_ = Eigen::Matrix3d::Zero();
  double t_s_ = 0.0;
  double last_edge_t_s_ = -1e300;
  std::int32_t last_count_ = 0;
  bool initialised_ = false;
  int gated_ = 0;  // measurements skipped in a row by the innovation gate
  std::uint64_t edge_updates_ = 0;
  std::uint64_t bound_updates_ = 0;
  EdgeTimingEstimate out_{};
};

}  // namespace petmoco::filter
