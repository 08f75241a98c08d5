// SPDX-License-Identifier: MIT
// One coherent real-time feedback sample of the board (the 60-quadlet block) and its decode.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>

#include "petmoco/board/encoder_velocity.hpp"
#include "petmoco/proto/rt_block.hpp"

namespace petmoco::board {

inline constexpr int kNumChannels = proto::kNumEncoders;  ///< 8 encoder channels
inline constexpr double kDefaultCountsPerMm = 60.0;       ///< the string encoders (x4 counts)

/// Why a feedback read gave no new sample (kOk: it did).
enum class ReadStatus : std::uint8_t {
  kOk,
  kTimeout,         ///< no valid reply in time
  kDroppedByBoard,  ///< the board answered with extra data only (bus generation, too long)
  kSendFailed,
  kReceiveFailed,
  kBadBlock,    ///< the reply did not decode as a 60-quadlet block
  kWrongBoard,  ///< STATUS [27:24] is not the board id this Board talks to
  kNotOpen,     ///< the Board has no transport (never on a Board made by open())
};
const char* readStatusName(ReadStatus status) noexcept;

/// Settings of the decode.
struct FeedbackConfig {
  double counts_per_mm = kDefaultCountsPerMm;  ///< mm = counts / counts_per_mm
  EncoderVelocityConfig velocity;              ///< dVRK rules (stock defaults)
};

/// One encoder channel of a sample. Counts are signed around the 0x800000 mid-range.
struct ChannelFeedback {
  std::int32_t count = 0;  ///< ENC_DATA [23:0] - 0x800000
  bool overflow = false;   ///< ENC_DATA [24] (sticky until a preload or a homing preload)
  /// PERIOD [28]: an illegal transition (both lines changed) among the last four events. The
  /// sticky error flag and the error count are in INDEX_STATUS, which is not in the block:
  /// Board::readIndexStatus() reads them separately.
  bool edge_error = false;
  bool partial = false;     ///< PERIOD [27]: fewer than five edges since reset
  bool dir_change = false;  ///< PERIOD [29]: velocity is reported 0
  // Index latch (INDEX_LATCH, petmoco quadlets 52..59).
  /// False while INDEX_LATCH reads its reset value 0: no index edge since reset (a latch at
  /// count 0 = -0x800000 with the counter wrapped to 0 reads 0 too, which never happens in use).
  bool index_latched = false;
  std::int32_t index_latch_count = 0;  ///< count at the last index edge - 0x800000
  bool index_latch_direction = false;  ///< 1 = counting up at the index edge
  bool index_latch_overflow = false;   ///< overflow flag at the index edge
  std::uint8_t index_count = 0;        ///< index pulses seen, 4 bits (wraps at 16)
  // Timing decode (dVRK Rev 7 rules) in counts, then the same in mm.
  EncoderVelocity velocity;  ///< raw PERIOD/QTR1/QTR5/RUN fields and v, a, predicted v in counts
  double position_mm = 0.0;
  double velocity_mm_s = 0.0;       ///< 4/period, 0 on overflow or direction change
  double acceleration_mm_s2 = 0.0;  ///< from QTR1/QTR5
  double predicted_mm_s = 0.0;      ///< velocity extrapolated with RUN
  double index_latch_mm = 0.0;
};

/// One real-time sample. `valid` is false after a failed read: then only `read_status`, the
/// counters and `valid` itself were written, the rest is the previous sample and must not be used.
struct Feedback {
  bool valid = false;
  ReadStatus read_status = ReadStatus::kNotOpen;
  std::uint64_t sequence = 0;  ///< successful reads so far (this sample's number, from 1)
  std::uint64_t failures = 0;  ///< failed reads so far
  // Board time: the host accumulates (q0 + 1) ticks of 49.152 MHz, as the stock host does. The
  // board's counter restarts at every snapshot, so when a reply is lost after the board took its
  // snapshot, that interval is missing from the sum (as with the stock host).
  std::uint32_t timestamp_ticks = 0;  ///< q0: cycles since the previous snapshot, minus 1
  std::uint64_t time_ticks = 0;       ///< sum of (q0 + 1) over the successful reads
  double time_s = 0.0;                ///< time_ticks / 49.152 MHz
  // Board state (q1 STATUS, q2 DIGIN).
  std::uint32_t status = 0;
  std::uint32_t digital_in = 0;
  std::uint8_t board_id = 0;               ///< STATUS [27:24]
  std::uint8_t num_channels_reported = 0;  ///< STATUS [31:28]
  bool watchdog_timeout = false;           ///< STATUS [23]
  bool power_enabled = false;              ///< STATUS [18]
  bool relay_on = false;                   ///< STATUS [16]
  std::uint8_t amp_enable = 0;             ///< STATUS [3:0]
  std::array<ChannelFeedback, kNumChannels> channel{};
};

/// Decodes the big-endian bytes of a 60-quadlet block (exactly 240 bytes) into `out`: every field
/// except the time sum, sequence and failure counters, which the reader keeps. Sets `valid`
/// and `read_status` (kOk or kBadBlock). Never throws, never allocates.
ReadStatus decodeFeedback(const std::uint8_t* block, std::size_t size, const FeedbackConfig& config,
                          Feedback& out) noexcept;

/// The same from an already decoded raw block.
void decodeFeedback(const proto::FeedbackRaw& raw, const FeedbackConfig& config,
                    Feedback& out) noexcept;

}  // namespace petmoco::board
