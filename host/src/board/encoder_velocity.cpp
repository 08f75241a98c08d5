// SPDX-License-Identifier: MIT
// Rev 7 edge-timing decode: velocity, acceleration and predicted velocity (AmpIO of
// jhu-cisst/mechatronics-software).
#include "petmoco/board/encoder_velocity.hpp"

#include <cmath>

namespace petmoco::board {
namespace {

double velocityOf(const EncoderVelocity& e, const EncoderVelocityConfig& config) {
  if (e.overflow || e.dir_change) return 0.0;
  if (config.zero_on_qtr5_reversal && e.qtr5_positive != e.positive) return 0.0;
  const double t = config.clock_period_s;
  // A zero period cannot come from the firmware; the stock host divides by 1 instead.
  const double p = e.period_ticks == 0 ? 1.0 : static_cast<double>(e.period_ticks);
  const double v = 4.0 / (p * t);
  return e.positive ? v : -v;
}

double accelerationOf(const EncoderVelocity& e, const EncoderVelocityConfig& config) {
  if (e.overflow) return 0.0;
  // Previous full cycle: drop the newest quarter, add back the one four edges earlier. A
  // saturated QTR5 makes it unknown: the stock host then takes the maximum.
  std::uint32_t period_prev = e.period_ticks - e.qtr1_ticks + e.qtr5_ticks;
  if (e.qtr5_overflow) period_prev = kVelCountMask;
  if (e.qtr1_ticks == 0 || e.qtr5_ticks == 0 || e.period_ticks == 0 || period_prev == 0) {
    return 0.0;
  }
  if (e.qtr1_mask != e.qtr5_mask) return 0.0;
  if (e.qtr1_positive != e.qtr5_positive || e.qtr1_positive != e.positive) return 0.0;
  if (!(1.0 / static_cast<double>(e.qtr1_ticks) <= config.accel_qtr1_threshold)) return 0.0;
  const double t = config.clock_period_s;
  const double q1 = e.qtr1_ticks;
  const double q5 = e.qtr5_ticks;
  const double a =
      8.0 * (q5 - q1) /
      (static_cast<double>(e.period_ticks) * static_cast<double>(period_prev) * t * t * (q1 + q5));
  return e.positive ? a : -a;
}

double predictedOf(const EncoderVelocity& e, double t) {
  const double v = e.velocity_cps;
  if (v == 0.0) return 0.0;  // not moving: do not predict
  const double pred =
      v + e.acceleration_cps2 * (static_cast<double>(e.period_ticks) * t / 2.0 + e.run_s);
  // Never change sign; never faster than one count in the time since the last edge.
  if (v > 0.0) {
    if (pred < 0.0) return 0.0;
    if (pred * e.run_s > 1.0) return 1.0 / e.run_s;
  } else {
    if (pred > 0.0) return 0.0;
    if (pred * e.run_s < -1.0) return -1.0 / e.run_s;
  }
  return pred;
}

}  // namespace

EncoderVelocity decodeEncoderVelocity(std::uint32_t period, std::uint32_t qtr1, std::uint32_t qtr5,
                                      std::uint32_t run,
                                      const EncoderVelocityConfig& config) noexcept {
  EncoderVelocity e;
  e.period_ticks = period & kVelCountMask;
  e.overflow = (period & kVelOverflowBit) != 0;
  e.positive = (period & kVelDirBit) != 0;
  e.dir_change = (period & kPeriodDirChangeBit) != 0;
  e.error = (period & kPeriodErrorBit) != 0;
  e.partial = (period & kPeriodPartialBit) != 0;
  e.qtr1_ticks = qtr1 & kVelCountMask;
  e.qtr1_overflow = (qtr1 & kVelOverflowBit) != 0;
  e.qtr1_positive = (qtr1 & kVelDirBit) != 0;
  e.qtr1_mask = static_cast<std::uint8_t>((qtr1 >> kQtrMaskShift) & 0xFu);
  e.qtr5_ticks = qtr5 & kVelCountMask;
  e.qtr5_overflow = (qtr5 & kVelOverflowBit) != 0;
  e.qtr5_positive = (qtr5 & kVelDirBit) != 0;
  e.qtr5_mask = static_cast<std::uint8_t>((qtr5 >> kQtrMaskShift) & 0xFu);
  e.run_ticks = run & kVelCountMask;
  e.run_overflow = (run & kVelOverflowBit) != 0;
  e.run_positive = (run & kVelDirBit) != 0;

  const double t = config.clock_period_s;
  e.run_s = static_cast<double>(e.run_ticks) * t;
  e.velocity_cps = velocityOf(e, config);
  e.acceleration_cps2 = accelerationOf(e, config);
  e.predicted_cps = predictedOf(e, t);
  return e;
}

EncoderVelocityMm toMm(const EncoderVelocity& v, double counts_per_mm) noexcept {
  EncoderVelocityMm mm;
  if (!(counts_per_mm > 0.0) || !std::isfinite(counts_per_mm)) return mm;
  mm.velocity_mm_s = v.velocity_cps / counts_per_mm;
  mm.acceleration_mm_s2 = v.acceleration_cps2 / counts_per_mm;
  mm.predicted_mm_s = v.predicted_cps / counts_per_mm;
  return mm;
}

}  // namespace petmoco::board
