// SPDX-License-Identifier: MIT
// Real-time block layouts: the dVRK Rev 7 feedback block (4 + 6N quadlets), petmoco's 60-quadlet
// block (Rev 7 with N = 8, then 8 INDEX_LATCH quadlets) and the Rev 7 write block (N DAC +
// control).
//
// Decoding gives raw quadlets per channel; physical units (velocity from PERIOD/QTR1/QTR5/RUN) are
// decoded elsewhere (petmoco::board). The bytes are the big-endian data of a block reply/write.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>

#include "petmoco/proto/packet.hpp"
#include "petmoco/proto/registers.hpp"

namespace petmoco::proto {

inline constexpr int kMaxChannels = 8;
inline constexpr std::size_t kRev7HeaderQuadlets = 4;    ///< timestamp, status, digin, temperature
inline constexpr std::size_t kRev7FieldsPerChannel = 6;  ///< ADC, pos, PERIOD, QTR1, QTR5, RUN

/// Quadlets of a Rev 7 feedback block for `num_channels` channels (28 for 4, 52 for 8).
constexpr std::size_t rev7BlockQuadlets(int num_channels) noexcept {
  return kRev7HeaderQuadlets + kRev7FieldsPerChannel * static_cast<std::size_t>(num_channels);
}
inline constexpr std::size_t kPetmocoBlockQuadlets = rev7BlockQuadlets(kNumEncoders) + kNumEncoders;
static_assert(kPetmocoBlockQuadlets == 60, "petmoco block is Rev 7 (N = 8) plus 8 index latches");
inline constexpr std::size_t kPetmocoBlockBytes = 4 * kPetmocoBlockQuadlets;

/// Raw quadlets of one channel, as the board reports them.
struct ChannelRaw {
  std::uint32_t adc = 0;          ///< {pot[15:0], current[15:0]}
  std::uint32_t position = 0;     ///< {7'0, overflow, count[23:0]}, count offset 0x800000
  std::uint32_t period = 0;       ///< PERIOD
  std::uint32_t qtr1 = 0;         ///< QTR1
  std::uint32_t qtr5 = 0;         ///< QTR5
  std::uint32_t run = 0;          ///< RUN
  std::uint32_t index_latch = 0;  ///< INDEX_LATCH (petmoco block only, else 0)
};

/// One real-time feedback block (raw).
struct FeedbackRaw {
  std::uint32_t timestamp = 0;  ///< 49.152 MHz ticks since the previous block read
  std::uint32_t status = 0;
  std::uint32_t digital_in = 0;
  std::uint32_t temperature = 0;  ///< {databuf_status[15:0], temp[15:0]}
  int num_channels = 0;
  bool has_index_latch = false;
  std::array<ChannelRaw, kMaxChannels> channel{};
};

/// Decodes a Rev 7 block of `num_channels` (1..8): `size` must be exactly 4*(4+6N) bytes.
/// Errors: kBadArgument (channel count), kTooShort / kBadLength (size).
CodecError decodeRev7Block(const std::uint8_t* in, std::size_t size, int num_channels,
                           FeedbackRaw& out) noexcept;
/// Decodes petmoco's 60-quadlet block (exactly 240 bytes).
CodecError decodePetmocoBlock(const std::uint8_t* in, std::size_t size, FeedbackRaw& out) noexcept;
/// Encodes a Rev 7 block of `num_channels` channels of `in` (board side).
EncodeResult encodeRev7Block(std::uint8_t* out, std::size_t capacity, const FeedbackRaw& in,
                             int num_channels) noexcept;
/// Encodes petmoco's 60-quadlet block (8 channels plus their index latches).
EncodeResult encodePetmocoBlock(std::uint8_t* out, std::size_t capacity,
                                const FeedbackRaw& in) noexcept;

/// Quadlet offsets inside a Rev 7 / petmoco block (channel index 0-based).
constexpr std::size_t adcOffset(int /*n*/, int ch) noexcept {
  return 4 + static_cast<std::size_t>(ch);
}
constexpr std::size_t positionOffset(int n, int ch) noexcept {
  return 4 + static_cast<std::size_t>(n) + static_cast<std::size_t>(ch);
}
constexpr std::size_t periodOffset(int n, int ch) noexcept {
  return 4 + 2 * static_cast<std::size_t>(n) + static_cast<std::size_t>(ch);
}
constexpr std::size_t qtr1Offset(int n, int ch) noexcept {
  return 4 + 3 * static_cast<std::size_t>(n) + static_cast<std::size_t>(ch);
}
constexpr std::size_t qtr5Offset(int n, int ch) noexcept {
  return 4 + 4 * static_cast<std::size_t>(n) + static_cast<std::size_t>(ch);
}
constexpr std::size_t runOffset(int n, int ch) noexcept {
  return 4 + 5 * static_cast<std::size_t>(n) + static_cast<std::size_t>(ch);
}
constexpr std::size_t indexLatchOffset(int ch) noexcept {
  return rev7BlockQuadlets(kNumEncoders) + static_cast<std::size_t>(ch);
}

/// ENC_DATA / position quadlet fields.
inline constexpr std::uint32_t kPositionCountMask = 0x00FFFFFF;
inline constexpr std::uint32_t kPositionOverflow = 0x01000000;
/// Signed count of a position quadlet: (q & 0xFFFFFF) - 0x800000.
constexpr std::int32_t positionCounts(std::uint32_t q) noexcept {
  return static_cast<std::int32_t>(q & kPositionCountMask) -
         static_cast<std::int32_t>(kEncMidRange);
}

/// INDEX_LATCH = {index_count[3:0] in [31:28], 2'b00, dir [25], overflow [24], count [23:0]}.
struct IndexLatch {
  std::uint8_t index_count = 0;  ///< 4-bit count of index pulses seen (wraps)
  bool direction = false;        ///< direction at the latch (1 = A leads B)
  bool overflow = false;         ///< position overflow flag at the latch
  std::uint32_t count = 0;       ///< latched 24-bit count (offset 0x800000)
};
constexpr IndexLatch decodeIndexLatch(std::uint32_t q) noexcept {
  IndexLatch latch;
  latch.index_count = static_cast<std::uint8_t>(q >> 28);
  latch.direction = ((q >> 25) & 1u) != 0;
  latch.overflow = ((q >> 24) & 1u) != 0;
  latch.count = q & kPositionCountMask;
  return latch;
}
constexpr std::uint32_t encodeIndexLatch(const IndexLatch& latch) noexcept {
  return (static_cast<std::uint32_t>(latch.index_count & 0xF) << 28) |
         (latch.direction ? (1u << 25) : 0u) | (latch.overflow ? (1u << 24) : 0u) |
         (latch.count & kPositionCountMask);
}

/// Rev 7 real-time write block: N DAC quadlets then one power-control quadlet.
struct WriteBlockRaw {
  int num_channels = 0;
  std::array<std::uint32_t, kMaxChannels>
      dac{};                  ///< [31] valid, [30] collect, [27:24] board, [15:0] DAC
  std::uint32_t control = 0;  ///< power/relay/amp-enable mask-value pairs
};
constexpr std::size_t rev7WriteBlockQuadlets(int num_channels) noexcept {
  return static_cast<std::size_t>(num_channels) + 1;
}
/// DAC quadlet from its fields.
constexpr std::uint32_t makeDacQuadlet(bool valid, bool collect, std::uint8_t board_id,
                                       std::uint16_t dac) noexcept {
  return (valid ? 0x80000000u : 0u) | (collect ? 0x40000000u : 0u) |
         (static_cast<std::uint32_t>(board_id & 0xF) << 24) | dac;
}
CodecError decodeRev7WriteBlock(const std::uint8_t* in, std::size_t size, int num_channels,
                                WriteBlockRaw& out) noexcept;
EncodeResult encodeRev7WriteBlock(std::uint8_t* out, std::size_t capacity,
                                  const WriteBlockRaw& in) noexcept;

}  // namespace petmoco::proto
