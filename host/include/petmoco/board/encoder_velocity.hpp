// SPDX-License-Identifier: MIT
// Decode of the edge-timing registers (PERIOD, QTR1, QTR5, RUN) as the stock dVRK host does for
// Rev 7.
#pragma once

#include <cstdint>

#include "petmoco/proto/registers.hpp"

namespace petmoco::board {

/// The firmware's timing clock (sysclk) and its period T (the board's clock, proto/registers.hpp).
using proto::kSysclkHz;
using proto::kSysclkPeriodS;

/// Bit fields of PERIOD, QTR1/QTR5 and RUN (docs/registers.md).
inline constexpr std::uint32_t kVelCountMask = 0x03FFFFFF;  ///< [25:0] 26-bit cycle count
inline constexpr std::uint32_t kVelOverflowBit = 0x80000000;
inline constexpr std::uint32_t kVelDirBit = 0x40000000;
inline constexpr std::uint32_t kPeriodDirChangeBit = 0x20000000;
inline constexpr std::uint32_t kPeriodErrorBit = 0x10000000;
inline constexpr std::uint32_t kPeriodPartialBit = 0x08000000;
inline constexpr int kQtrMaskShift = 26;  ///< QTR1/QTR5 [29:26] edge mask {A up, B up, A dn, B dn}

/// Decoder settings.
struct EncoderVelocityConfig {
  double clock_period_s = kSysclkPeriodS;
  /// Acceleration is computed only while 1/QTR1 (QTR1 in clock ticks) is at most this value, as
  /// the stock `GetEncoderAcceleration(percent_threshold)`; the stock default 1.0 never disables
  /// it.
  double accel_qtr1_threshold = 1.0;
  /// Not in the stock host (off by default): also report velocity 0 when QTR5's direction differs
  /// from PERIOD's. Our firmware's PERIOD [29] already covers q5, the edge that starts the full
  /// cycle; firmware whose [29] covers only q1..q4 leaves a reversal right at the start of the
  /// cycle unflagged, and the cycle then spans 3 counts, not 4. This option catches that on the
  /// host.
  bool zero_on_qtr5_reversal = false;
};

/// The decoded registers of one channel: the raw fields and what the host computes from them.
struct EncoderVelocity {
  // Raw fields.
  std::uint32_t period_ticks = 0;  ///< PERIOD [25:0]: the last four quarter cycles
  std::uint32_t qtr1_ticks = 0;    ///< QTR1 [25:0]: the newest quarter cycle
  std::uint32_t qtr5_ticks = 0;    ///< QTR5 [25:0]: the quarter four edges earlier
  std::uint32_t run_ticks = 0;     ///< RUN [25:0]: time since the last edge
  bool overflow = false;           ///< PERIOD [31]
  bool positive = false;           ///< PERIOD [30]: direction of the newest edge (1 = count up)
  bool dir_change = false;         ///< PERIOD [29]
  bool error = false;              ///< PERIOD [28]: an illegal transition among the last four
  bool partial = false;            ///< PERIOD [27]: fewer than five edges since reset
  bool qtr1_overflow = false, qtr1_positive = false;
  bool qtr5_overflow = false, qtr5_positive = false;
  std::uint8_t qtr1_mask = 0, qtr5_mask = 0;
  bool run_overflow = false;  ///< RUN [31]
  bool run_positive = false;  ///< RUN [30]: direction of the last legal edge
  // Computed, in counts.
  double velocity_cps = 0.0;       ///< ±4/(PERIOD·T); 0 on overflow or direction change
  double acceleration_cps2 = 0.0;  ///< 8(Q5−Q1)/(P·Pprev·T²·(Q1+Q5)), signed; 0 when invalid
  double predicted_cps = 0.0;  ///< v + a·(P·T/2 + RUN·T), same sign as v, |·| ≤ 1/(RUN·T)
  double run_s = 0.0;          ///< RUN·T
};

/// Decode one channel's four quadlets. Never throws, never allocates.
EncoderVelocity decodeEncoderVelocity(std::uint32_t period, std::uint32_t qtr1, std::uint32_t qtr5,
                                      std::uint32_t run,
                                      const EncoderVelocityConfig& config = {}) noexcept;

/// The three estimates in millimetres.
struct EncoderVelocityMm {
  double velocity_mm_s = 0.0;
  double acceleration_mm_s2 = 0.0;
  double predicted_mm_s = 0.0;
};

/// Convert the estimates of `v` to mm with `counts_per_mm` (60 for the string encoders); a
/// non-positive or non-finite scale gives zeros.
EncoderVelocityMm toMm(const EncoderVelocity& v, double counts_per_mm) noexcept;

}  // namespace petmoco::board
