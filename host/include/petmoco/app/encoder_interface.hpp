// SPDX-License-Identifier: MIT
// The 1 kHz encoder-interface component: counts -> lengths -> FK (warm) -> Jacobian -> twist ->
// 30-sample moving averages (the paper) or per-string edge-timing Kalman filters ->
// HeadMeasurement.
#pragma once

#include <array>
#include <cstdint>

#include "petmoco/control/io.hpp"
#include "petmoco/control/plausibility.hpp"
#include "petmoco/filter/edge_timing_kalman.hpp"
#include "petmoco/filter/moving_average.hpp"
#include "petmoco/kin/forward_kinematics.hpp"
#include "petmoco/rt/latest_value.hpp"

namespace petmoco::app {

/// Which string rate the encoder interface turns into the helmet twist.
enum class RateSource : std::uint8_t {
  kBoardVelocity,   ///< The board's edge-timing velocity 4/period (the paper's l_dot_m).
  kBoardPredicted,  ///< The board's predicted velocity (extrapolated with RUN and QTR1/QTR5).
  kDifference,      ///< Difference of consecutive lengths over their timestamps.
};
const char* toString(RateSource source) noexcept;
/// How the encoder interface turns samples into e_x and e_x_dot.
enum class Estimator : std::uint8_t {
  /// The paper: FK of the raw lengths, J^-1 of the board's velocities, each averaged over
  /// filter_window samples (14.5 ms delay at 1 kHz).
  kMovingAverage,
  /// Ours: an EdgeTimingKalman per string (counts, edge times, cycle velocity, QTR1/QTR5
  /// acceleration), then FK of the estimated lengths and J^-1 of the estimated rates and
  /// accelerations, at the sample time (docs/filters.md). Needs EncoderSample::timing; without
  /// it the filters see only the counts.
  kEdgeTimingKalman
};
const char* toString(Estimator estimator) noexcept;

/// Settings of the encoder interface.

struct EncoderInterfaceConfig {
  kin::FkOptions fk;       ///< FK settings (warm start is always used).
  int filter_window = 30;  ///< The paper's 30-sample moving average on e_x and e_x_dot.
  /// The rates the moving-average path uses (kMovingAverage only; the Kalman filters take the
  /// board's velocity and acceleration with their timing).
  RateSource rate_source = RateSource::kBoardVelocity;
  Estimator estimator = Estimator::kMovingAverage;
  filter::EdgeTimingKalmanConfig kalman;  ///< In counts (the string encoders' 60 counts/mm).
  /// The board's edge-timing velocity against its counts (HeadMeasurement::fault).
  control::CountRateConfig count_rate;
};

/// Counters of the encoder interface.
struct EncoderInterfaceCounters {
  std::uint64_t cycles = 0;
  std::uint64_t read_failures = 0;
  std::uint64_t fk_failures = 0;      ///< Samples whose FK status was not kConverged.
  std::uint64_t rate_mismatches = 0;  ///< Samples whose count-rate check failed.
  std::uint64_t published = 0;
};

/// The encoder interface of the paper's system (section 2): every cycle reads one sample and
/// publishes a HeadMeasurement. String rates come from the board's count rates when valid, else
/// from the difference of consecutive lengths over their timestamps. FK warm-starts from the last
/// accepted pose; a sample whose FK is not kConverged is published with its status (so the safety
/// check stops the loop) and is not fed to the filters. Every sample with board rates also goes
/// through the count-versus-velocity check (control::CountRateMonitor); a disagreement is
/// published in HeadMeasurement::fault, which the safety monitor turns into a latched stop. The
/// rotation part of e_x is the rotation vector log(R_ring_helmet), averaged component-wise.
class EncoderInterface {
 public:
  /// `platform` must outlive the component. @throws petmoco::ConfigError (filter window < 1).
  EncoderInterface(const kin::StringPlatform& platform, const EncoderInterfaceConfig& config = {});

  /// The processing of one sample (no I/O). Allocation-free, never throws.
  control::HeadMeasurement process(const control::EncoderSample& sample) noexcept;

  /// The estimator in use.
  Estimator estimator() const noexcept { return estimator_; }

  /// One cycle: read from `source`; on success process and publish into `out`. Returns false if
  /// the read failed (nothing published; the consumer's staleness check sees the gap).
  bool runOnce(control::MeasurementSource& source,
               rt::LatestValue<control::HeadMeasurement>& out) noexcept;

  /// Restart the filters and FK from `pose` (e.g. after a cold-start solve).
  void reset(const kin::Pose& pose = kin::Pose::identity()) noexcept;

  const EncoderInterfaceCounters& counters() const noexcept { return counters_; }
  const control::HeadMeasurement& last() const noexcept { return last_; }

 private:
  control::HeadMeasurement processKalman(const control::EncoderSample& sample,
                                         control::HeadMeasurement& m) noexcept;

  const kin::StringPlatform* platform_;
  kin::ForwardKinematicsTracker tracker_;
  std::array<filter::MovingAverage, 6> pose_filters_;
  std::array<filter::MovingAverage, 6> twist_filters_;
  std::array<filter::EdgeTimingKalman, 6> kalman_;
  Estimator estimator_;
  bool kalman_reset_ = true;
  control::EncoderSample sample_;
  control::HeadMeasurement last_;
  kin::Vector6 previous_lengths_ = kin::Vector6::Zero();
  std::int64_t previous_t_ns_ = 0;
  bool have_previous_ = false;
  std::uint64_t sequence_ = 0;
  EncoderInterfaceCounters counters_;
  RateSource rate_source_;
  control::CountRateMonitor rate_check_;
};

}  // namespace petmoco::app
