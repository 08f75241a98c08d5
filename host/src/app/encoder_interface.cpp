// SPDX-License-Identifier: MIT
// The 1 kHz encoder interface: counts -> lengths -> FK -> Jacobian -> twist -> moving averages.
#include "petmoco/app/encoder_interface.hpp"

namespace petmoco::app {
namespace {

constexpr double kSPerNs = 1e-9;

std::array<filter::MovingAverage, 6> makeFilters(int window) {
  return {filter::MovingAverage(window), filter::MovingAverage(window),
          filter::MovingAverage(window), filter::MovingAverage(window),
          filter::MovingAverage(window), filter::MovingAverage(window)};
}

}  // namespace

EncoderInterface::EncoderInterface(const kin::StringPlatform& platform,
                                   const EncoderInterfaceConfig& config)
    : platform_(&platform),
      tracker_(platform, config.fk),
      pose_filters_(makeFilters(config.filter_window)),
      twist_filters_(makeFilters(config.filter_window)),
      kalman_{filter::EdgeTimingKalman(config.kalman), filter::EdgeTimingKalman(config.kalman),
              filter::EdgeTimingKalman(config.kalman), filter::EdgeTimingKalman(config.kalman),
              filter::EdgeTimingKalman(config.kalman), filter::EdgeTimingKalman(config.kalman)},
      estimator_(config.estimator),
      rate_source_(config.rate_source),
      rate_check_(config.count_rate) {}

const char* toString(RateSource source) noexcept {
  switch (source) {
    case RateSource::kBoardVelocity:
      return "board-velocity";
    case RateSource::kBoardPredicted:
      return "board-predicted";
    case RateSource::kDifference:
      return "difference";
  }
  return "?";
}

const char* toString(Estimator estimator) noexcept {
  switch (estimator) {
    case Estimator::kMovingAverage:
      return "moving-average";
    case Estimator::kEdgeTimingKalman:
      return "edge-timing-kalman";
  }
  return "?";
}

void EncoderInterface::reset(const kin::Pose& pose) noexcept {
  tracker_.reset(pose);
  for (auto& f : pose_filters_) f.reset();
  for (auto& f : twist_filters_) f.reset();
  kalman_reset_ = true;
  rate_check_.reset();
  have_previous_ = false;
}

control::HeadMeasurement EncoderInterface::process(const control::EncoderSample& sample) noexcept {
  ++counters_.cycles;
  control::HeadMeasurement m;
  m.t_ns = sample.t_ns;
  m.sequence = ++sequence_;
  m.lengths_mm = platform_->lengthsFromCounts(sample.counts);
  m.fault = rate_check_.update(sample);
  if (m.fault.reason != control::SafetyReason::kNone) ++counters_.rate_mismatches;
  if (estimator_ == Estimator::kEdgeTimingKalman) return processKalman(sample, m);

  const kin::FkResult fk = tracker_.update(m.lengths_mm);
  m.fk_status = fk.status;
  m.fk_iterations = fk.iterations;
  m.fk_residual_mm = fk.residual_mm;
  m.fk_condition = fk.condition;
  m.T_ring_helmet = fk.T_ring_helmet;

  if (sample.rates_valid && rate_source_ != RateSource::kDifference) {
    m.rates_mm_s = platform_->stringRatesFromCountRates(rate_source_ == RateSource::kBoardPredicted
                                                            ? sample.predicted_rates_cps
                                                            : sample.count_rates_cps);
  } else if (have_previous_ && sample.t_ns > previous_t_ns_) {
    const double dt_s = static_cast<double>(sample.t_ns - previous_t_ns_) * kSPerNs;
    m.rates_mm_s = (m.lengths_mm - previous_lengths_) / dt_s;
  }  // else: the first sample has no rate (zeros)
  previous_lengths_ = m.lengths_mm;
  previous_t_ns_ = sample.t_ns;
  have_previous_ = true;

  if (fk.status != kin::FkStatus::kConverged) {
    ++counters_.fk_failures;
    // Keep the previous filtered values; the status tells the consumer to stop.
    m.e_x = last_.e_x;
    m.e_xdot = last_.e_xdot;
    m.twist_raw = last_.twist_raw;
    m.filter_ready = last_.filter_ready;
    last_ = m;
    return m;
  }

  m.twist_raw = platform_->twistFromStringRates(m.T_ring_helmet, m.rates_mm_s);
  kin::Vector6 x;
  x.head<3>() = m.T_ring_helmet.translation_mm;
  x.tail<3>() = kin::logSo3(m.T_ring_helmet.rotation);
  for (int i = 0; i < 6; ++i) {
    const auto k = static_cast<std::size_t>(i);
    m.e_x[i] = pose_filters_[k].push(x[i]);
    m.e_xdot[i] = twist_filters_[k].push(m.twist_raw[i]);
  }
  m.filter_ready = pose_filters_[0].ready();
  last_ = m;
  return m;
}

control::HeadMeasurement EncoderInterface::processKalman(const control::EncoderSample& sample,
                                                         control::HeadMeasurement& m) noexcept {
  // Per string: count + edge timing -> position, rate, acceleration (counts) at the sample time.
  const double t_s = static_cast<double>(sample.t_ns) * kSPerNs;
  const kin::Vector6& offsets = platform_->offsets();
  const kin::Vector6& cpm = platform_->countsPerMm();
  kin::Vector6 lengths, rates, accels;
  for (int i = 0; i < kin::kNumStrings; ++i) {
    const auto k = static_cast<std::size_t>(i);
    filter::EdgeSample in;
    in.count = sample.counts[k];
    if (sample.timing_valid) {
      in.timing = sample.timing[k];
      in.velocity_cps = sample.count_rates_cps[i];
      in.acceleration_cps2 = sample.count_accel_cps2[i];
    }
    if (kalman_reset_) kalman_[k].reset(in.count, t_s);
    const filter::EdgeTimingEstimate& e = kalman_[k].update(in, t_s);
    lengths[i] = offsets[i] + e.position / cpm[i];
    rates[i] = e.velocity / cpm[i];
    accels[i] = e.acceleration / cpm[i];
  }
  kalman_reset_ = false;
  m.rates_mm_s = rates;

  const kin::FkResult fk = tracker_.update(lengths);
  m.fk_status = fk.status;
  m.fk_iterations = fk.iterations;
  m.fk_residual_mm = fk.residual_mm;
  m.fk_condition = fk.condition;
  m.T_ring_helmet = fk.T_ring_helmet;
  if (fk.status != kin::FkStatus::kConverged) {
    ++counters_.fk_failures;
    m.e_x = last_.e_x;
    m.e_xdot = last_.e_xdot;
    m.e_xddot = last_.e_xddot;
    m.twist_raw = last_.twist_raw;
    m.filter_ready = last_.filter_ready;
    last_ = m;
    return m;
  }
  m.twist_raw = platform_->twistFromStringRates(m.T_ring_helmet, rates);
  m.e_x.head<3>() = m.T_ring_helmet.translation_mm;
  m.e_x.tail<3>() = kin::logSo3(m.T_ring_helmet.rotation);
  m.e_xdot = m.twist_raw;
  // Acceleration: J x_ddot = l_ddot - J_dot x_dot; the J_dot term (of order |omega| |v|, a few
  // mm/s^2 for head motion) is left out.
  m.e_xddot = platform_->twistFromStringRates(m.T_ring_helmet, accels);
  m.filter_ready = true;
  last_ = m;
  return m;
}

bool EncoderInterface::runOnce(control::MeasurementSource& source,
                               rt::LatestValue<control::HeadMeasurement>& out) noexcept {
  if (!source.read(sample_)) {
    ++counters_.read_failures;
    return false;
  }
  out.publish(process(sample_));
  ++counters_.published;
  return true;
}

}  // namespace petmoco::app
