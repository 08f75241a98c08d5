// SPDX-License-Identifier: MIT
// Host decode of PERIOD/QTR1/QTR5/RUN against hand-computed values (AmpIO,
// jhu-cisst/mechatronics-software).
#include "petmoco/board/encoder_velocity.hpp"

#include <gtest/gtest.h>

#include <cstdint>

namespace petmoco::board {
namespace {

constexpr std::uint32_t kPos = kVelDirBit;
constexpr double kT = 1.0 / 49.152e6;  // sysclk period
constexpr std::uint32_t qtr(std::uint32_t mask, bool positive, std::uint32_t ticks) {
  return (positive ? kVelDirBit : 0u) | (mask << 26) | ticks;
}

TEST(EncoderVelocity, VelocityIsFourOverPeriodSignedByDirection) {
  // P = 49152 ticks = 1 ms at 49.152 MHz: 4 counts per ms = 4000 counts/s.
  const EncoderVelocity f =
      decodeEncoderVelocity(kPos | 49152u, qtr(8, true, 12288), qtr(8, true, 12288), kPos | 0u);
  EXPECT_DOUBLE_EQ(f.velocity_cps, 4000.0);
  EXPECT_DOUBLE_EQ(f.acceleration_cps2, 0.0);  // Q1 == Q5
  EXPECT_DOUBLE_EQ(f.predicted_cps, 4000.0);   // a = 0, RUN = 0: no cap
  EXPECT_EQ(f.period_ticks, 49152u);
  EXPECT_TRUE(f.positive);
  const EncoderVelocity b =
      decodeEncoderVelocity(49152u, qtr(8, false, 12288), qtr(8, false, 12288), 0u);
  EXPECT_DOUBLE_EQ(b.velocity_cps, -4000.0);
  EXPECT_DOUBLE_EQ(b.predicted_cps, -4000.0);
  // In mm at 60 counts/mm: 66.67 mm/s.
  EXPECT_DOUBLE_EQ(toMm(b, 60.0).velocity_mm_s, -4000.0 / 60.0);
  EXPECT_DOUBLE_EQ(toMm(b, 0.0).velocity_mm_s, 0.0);
}

TEST(EncoderVelocity, OverflowOrDirectionChangeGiveZeroButErrorAndPartialDoNot) {
  const std::uint32_t q = qtr(8, true, 12288);
  EXPECT_EQ(decodeEncoderVelocity(kVelOverflowBit | kPos | 49152u, q, q, 0).velocity_cps, 0.0);
  EXPECT_EQ(decodeEncoderVelocity(kPeriodDirChangeBit | kPos | 49152u, q, q, 0).velocity_cps, 0.0);
  const EncoderVelocity e =
      decodeEncoderVelocity(kPeriodErrorBit | kPeriodPartialBit | kPos | 49152u, q, q, 0);
  EXPECT_DOUBLE_EQ(e.velocity_cps, 4000.0);  // the stock host reports the flags, keeps v
  EXPECT_TRUE(e.error);
  EXPECT_TRUE(e.partial);
  EXPECT_FALSE(e.overflow);
  // The stock host divides by 1 for a zero period (cannot come from the firmware).
  EXPECT_DOUBLE_EQ(decodeEncoderVelocity(kPos, q, q, 0).velocity_cps, 4.0 * kSysclkHz);
}

TEST(EncoderVelocity, AccelerationAndPredictionMatchHandValues) {
  // P = 4000, Q1 = 1000, Q5 = 1100 -> Pprev = 4000 - 1000 + 1100 = 4100.
  // a = 8 (Q5 - Q1) / (P Pprev T^2 (Q1 + Q5)) = 800 / (4000 * 4100 * 2100) * 49.152e6^2
  //   = 800 / 3.444e10 * 2.415919104e15 = 5.6118910662e7 counts/s^2.
  // v = 4 / (4000 T) = 49152 counts/s; RUN = 500: v_p = v + a (P/2 + RUN) T
  //   = 49152 + 5.6118910662e7 * 2500 / 49.152e6 = 52006.3554 counts/s < 1/(500 T) = 98304.
  const EncoderVelocity f =
      decodeEncoderVelocity(kPos | 4000u, qtr(4, true, 1000), qtr(4, true, 1100), kPos | 500u);
  EXPECT_NEAR(f.acceleration_cps2, 5.6118910662e7, 1.0);
  EXPECT_DOUBLE_EQ(f.velocity_cps, 49152.0);
  EXPECT_NEAR(f.predicted_cps, 52006.3554, 1e-3);
  EXPECT_NEAR(f.run_s, 500.0 / 49.152e6, 1e-15);
  // Backward: everything negates.
  const EncoderVelocity b =
      decodeEncoderVelocity(4000u, qtr(4, false, 1000), qtr(4, false, 1100), 500u);
  EXPECT_NEAR(b.acceleration_cps2, -5.6118910662e7, 1.0);
  EXPECT_NEAR(b.predicted_cps, -52006.3554, 1e-3);
}

TEST(EncoderVelocity, PredictionIsCappedAtOneCountPerRunTime) {
  // Same fields, RUN = 2000: v_p = 49152 + 5.61e7 * 4000 / 49.152e6 = 53719 > 1/(2000 T) = 24576.
  const EncoderVelocity f =
      decodeEncoderVelocity(kPos | 4000u, qtr(4, true, 1000), qtr(4, true, 1100), kPos | 2000u);
  EXPECT_DOUBLE_EQ(f.predicted_cps, 24576.0);
  const EncoderVelocity b =
      decodeEncoderVelocity(4000u, qtr(4, false, 1000), qtr(4, false, 1100), 2000u);
  EXPECT_DOUBLE_EQ(b.predicted_cps, -24576.0);
}

TEST(EncoderVelocity, PredictionCapStartsAtOneCountSinceTheLastEdge) {
  // RUN = 1000: v_p = 49152 + 5.61e7 * 3000 / 49.152e6 = 52576, 7 % over 1/(1000 T) = 49152:
  // capped.
  const EncoderVelocity over =
      decodeEncoderVelocity(kPos | 4000u, qtr(4, true, 1000), qtr(4, true, 1100), kPos | 1000u);
  EXPECT_DOUBLE_EQ(over.predicted_cps, 1.0 / (1000 * kT));
  // RUN = 500: a = 800 / (4000 * 4100 * 2100) * 49.152e6^2 = 5.6119e7, v_p = 49152 + a * 2500 T
  // = 52006.4 < 1/(500 T) = 98304: not capped.
  const EncoderVelocity under =
      decodeEncoderVelocity(kPos | 4000u, qtr(4, true, 1000), qtr(4, true, 1100), kPos | 500u);
  EXPECT_NEAR(under.predicted_cps, 49152.0 + under.acceleration_cps2 * 2500 * kT, 1e-6);
  EXPECT_NEAR(under.predicted_cps, 52006.4, 0.1);
}

TEST(EncoderVelocity, PredictionNeverChangesSign) {
  // Decelerating: Q1 = 1100, Q5 = 1000, P = 4000, Pprev = 3900:
  // a = -800 / (4000 * 3900 * 2100) * 49.152e6^2 = -5.8996e7; RUN = 40000:
  // v + a (2000 + 40000) T = 49152 - 5.8996e7 * 8.545e-4 = -1.26e3 < 0 -> 0.
  const EncoderVelocity f =
      decodeEncoderVelocity(kPos | 4000u, qtr(1, true, 1100), qtr(1, true, 1000), kPos | 40000u);
  EXPECT_LT(f.acceleration_cps2, -5.8e7);
  EXPECT_DOUBLE_EQ(f.predicted_cps, 0.0);
  const EncoderVelocity b =
      decodeEncoderVelocity(4000u, qtr(1, false, 1100), qtr(1, false, 1000), 40000u);
  EXPECT_DOUBLE_EQ(b.predicted_cps, 0.0);
  // Not moving: no prediction even with an acceleration.
  const EncoderVelocity z = decodeEncoderVelocity(kPeriodDirChangeBit | kPos | 4000u,
                                                  qtr(1, true, 1100), qtr(1, true, 1000), 0u);
  EXPECT_EQ(z.predicted_cps, 0.0);
}

TEST(EncoderVelocity, AccelerationIsZeroWhenInvalid) {
  const std::uint32_t p = kPos | 4000u;
  const std::uint32_t q1 = qtr(4, true, 1000);
  const std::uint32_t q5 = qtr(4, true, 1100);
  EXPECT_NE(decodeEncoderVelocity(p, q1, q5, 0).acceleration_cps2, 0.0);
  EXPECT_EQ(decodeEncoderVelocity(p | kVelOverflowBit, q1, q5, 0).acceleration_cps2, 0.0);
  EXPECT_EQ(decodeEncoderVelocity(p, q1, qtr(8, true, 1100), 0).acceleration_cps2, 0.0);   // mask
  EXPECT_EQ(decodeEncoderVelocity(p, q1, qtr(4, false, 1100), 0).acceleration_cps2, 0.0);  // dir
  EXPECT_EQ(decodeEncoderVelocity(4000u, q1, q5, 0).acceleration_cps2, 0.0);  // P dir differs
  EXPECT_EQ(decodeEncoderVelocity(p, qtr(4, true, 0), q5, 0).acceleration_cps2, 0.0);
  EXPECT_EQ(decodeEncoderVelocity(p, q1, qtr(4, true, 0), 0).acceleration_cps2, 0.0);
  EXPECT_EQ(decodeEncoderVelocity(kPos, q1, q5, 0).acceleration_cps2, 0.0);
  // Pprev = P - Q1 + Q5 = 0: 1000 - 1000 + 0 is caught by Q5 = 0; 900 - 1000 + 100 = 0:
  EXPECT_EQ(decodeEncoderVelocity(kPos | 900u, q1, qtr(4, true, 100), 0).acceleration_cps2, 0.0);
  // Threshold on 1/Q1 (ticks): 1/1000 > 1e-4 disables it, 1/1000 <= 1e-3 keeps it.
  EncoderVelocityConfig cfg;
  cfg.accel_qtr1_threshold = 1e-4;
  EXPECT_EQ(decodeEncoderVelocity(p, q1, q5, 0, cfg).acceleration_cps2, 0.0);
  cfg.accel_qtr1_threshold = 1e-3;
  EXPECT_NE(decodeEncoderVelocity(p, q1, q5, 0, cfg).acceleration_cps2, 0.0);
}

TEST(EncoderVelocity, RawFieldsAreSplitOut) {
  const EncoderVelocity f =
      decodeEncoderVelocity(0xFBFFFFFFu, 0xA4000123u, 0x58000456u, 0xC0000789u);
  EXPECT_TRUE(f.overflow && f.positive && f.dir_change && f.error && f.partial);
  EXPECT_EQ(f.period_ticks, 0x3FFFFFFu);
  EXPECT_TRUE(f.qtr1_overflow);
  EXPECT_FALSE(f.qtr1_positive);
  EXPECT_EQ(f.qtr1_mask, 0x9u);  // 0xA4 >> 2 & 0xF: [29:26] of 0xA4000123 = 1001
  EXPECT_EQ(f.qtr1_ticks, 0x123u);
  EXPECT_FALSE(f.qtr5_overflow);
  EXPECT_TRUE(f.qtr5_positive);
  EXPECT_EQ(f.qtr5_mask, 0x6u);  // 0x58000456: [29:26] = 0110
  EXPECT_EQ(f.qtr5_ticks, 0x456u);
  EXPECT_TRUE(f.run_overflow && f.run_positive);
  EXPECT_EQ(f.run_ticks, 0x789u);
}

TEST(EncoderVelocity, OptionalQtr5ReversalCheckZeroesVelocity) {
  // PERIOD positive with no dir change, but QTR5 (the edge that starts the cycle) negative.
  const std::uint32_t period = kPos | 49152u;
  const std::uint32_t q1 = qtr(8, true, 12288);
  const std::uint32_t q5 = qtr(8, false, 12288);
  EXPECT_DOUBLE_EQ(decodeEncoderVelocity(period, q1, q5, 0).velocity_cps, 4000.0);  // stock
  EncoderVelocityConfig cfg;
  cfg.zero_on_qtr5_reversal = true;
  EXPECT_EQ(decodeEncoderVelocity(period, q1, q5, 0, cfg).velocity_cps, 0.0);
  EXPECT_DOUBLE_EQ(decodeEncoderVelocity(period, q1, q1, 0, cfg).velocity_cps, 4000.0);
}

}  // namespace
}  // namespace petmoco::board
