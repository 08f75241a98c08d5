// SPDX-License-Identifier: MIT
// Decode of the 60-quadlet real-time block into one Feedback sample (no allocation, no throw).
#include "petmoco/board/feedback.hpp"

#include <cmath>

namespace petmoco::board {

const char* readStatusName(ReadStatus status) noexcept {
  switch (status) {
    case ReadStatus::kOk:
      return "ok";
    case ReadStatus::kTimeout:
      return "timeout";
    case ReadStatus::kDroppedByBoard:
      return "dropped by board (extra data only)";
    case ReadStatus::kSendFailed:
      return "send failed";
    case ReadStatus::kReceiveFailed:
      return "receive failed";
    case ReadStatus::kBadBlock:
      return "bad block";
    case ReadStatus::kWrongBoard:
      return "wrong board";
    case ReadStatus::kNotOpen:
      return "not open";
  }
  return "unknown read status";
}

void decodeFeedback(const proto::FeedbackRaw& raw, const FeedbackConfig& config,
                    Feedback& out) noexcept {
  const double scale = config.counts_per_mm;
  const bool scale_ok = scale > 0.0 && std::isfinite(scale);
  const double inv = scale_ok ? 1.0 / scale : 0.0;
  out.timestamp_ticks = raw.timestamp;
  out.status = raw.status;
  out.digital_in = raw.digital_in;
  out.num_channels_reported = static_cast<std::uint8_t>(raw.status >> 28);
  out.board_id = static_cast<std::uint8_t>((raw.status >> 24) & 0xFu);
  out.watchdog_timeout = (raw.status & (1u << 23)) != 0;
  out.power_enabled = (raw.status & (1u << 18)) != 0;
  out.relay_on = (raw.status & (1u << 16)) != 0;
  out.amp_enable = static_cast<std::uint8_t>(raw.status & 0xFu);
  for (int k = 0; k < kNumChannels; ++k) {
    const proto::ChannelRaw& in = raw.channel[static_cast<std::size_t>(k)];
    ChannelFeedback& c = out.channel[static_cast<std::size_t>(k)];
    c.count = proto::positionCounts(in.position);
    c.overflow = (in.position & proto::kPositionOverflow) != 0;
    c.velocity = decodeEncoderVelocity(in.period, in.qtr1, in.qtr5, in.run, config.velocity);
    c.edge_error = c.velocity.error;
    c.partial = c.velocity.partial;
    c.dir_change = c.velocity.dir_change;
    const proto::IndexLatch latch = proto::decodeIndexLatch(in.index_latch);
    c.index_latched = in.index_latch != 0;
    c.index_latch_count = proto::positionCounts(latch.count);
    c.index_latch_direction = latch.direction;
    c.index_latch_overflow = latch.overflow;
    c.index_count = latch.index_count;
    const EncoderVelocityMm mm = toMm(c.velocity, scale);
    c.position_mm = static_cast<double>(c.count) * inv;
    c.index_latch_mm = static_cast<double>(c.index_latch_count) * inv;
    c.velocity_mm_s = mm.velocity_mm_s;
    c.acceleration_mm_s2 = mm.acceleration_mm_s2;
    c.predicted_mm_s = mm.predicted_mm_s;
  }
  out.valid = true;
  out.read_status = ReadStatus::kOk;
}

ReadStatus decodeFeedback(const std::uint8_t* block, std::size_t size, const FeedbackConfig& config,
                          Feedback& out) noexcept {
  proto::FeedbackRaw raw;
  if (block == nullptr || proto::decodePetmocoBlock(block, size, raw) != proto::CodecError::kOk) {
    out.valid = false;
    out.read_status = ReadStatus::kBadBlock;
    return out.read_status;
  }
  decodeFeedback(raw, config, out);
  return ReadStatus::kOk;
}

}  // namespace petmoco::board
