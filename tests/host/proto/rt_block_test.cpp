// SPDX-License-Identifier: MIT
// Real-time block layout tests: offsets from the tables of docs/registers.md
// (the Rev 7 firmware and AmpIO of the dVRK), written out by hand here rather than taken from the
// codec.
#include "petmoco/proto/rt_block.hpp"

#include <gtest/gtest.h>

#include <cstdint>
#include <vector>

namespace petmoco::proto {
namespace {

// A block whose quadlet i reads 0xA5000000 + i, so each field shows where it came from.
std::vector<std::uint8_t> indexedBlock(std::size_t quads) {
  std::vector<std::uint8_t> b(4 * quads);
  for (std::size_t i = 0; i < quads; ++i)
    storeBe32(b.data() + 4 * i, 0xA5000000u + static_cast<std::uint32_t>(i));
  return b;
}

TEST(Rev7Block, FourChannelsUseTheFirmwareTableOffsets) {
  // Rev 7 table: 0 ts, 1 status, 2 digin, 3 temp, 4-7 ADC, 8-11 pos, 12-15 PERIOD, 16-19 QTR1,
  // 20-23 QTR5, 24-27 RUN.
  const auto b = indexedBlock(28);
  FeedbackRaw fb;
  ASSERT_EQ(decodeRev7Block(b.data(), b.size(), 4, fb), CodecError::kOk);
  EXPECT_EQ(fb.num_channels, 4);
  EXPECT_FALSE(fb.has_index_latch);
  EXPECT_EQ(fb.timestamp, 0xA5000000u);
  EXPECT_EQ(fb.status, 0xA5000001u);
  EXPECT_EQ(fb.digital_in, 0xA5000002u);
  EXPECT_EQ(fb.temperature, 0xA5000003u);
  for (int ch = 0; ch < 4; ++ch) {
    const auto& c = fb.channel[static_cast<std::size_t>(ch)];
    const std::uint32_t base = 0xA5000000u + static_cast<std::uint32_t>(ch);
    EXPECT_EQ(c.adc, base + 4);
    EXPECT_EQ(c.position, base + 8);
    EXPECT_EQ(c.period, base + 12);
    EXPECT_EQ(c.qtr1, base + 16);
    EXPECT_EQ(c.qtr5, base + 20);
    EXPECT_EQ(c.run, base + 24);
  }
  EXPECT_EQ(fb.channel[4].position, 0u);
}

TEST(PetmocoBlock, SixtyQuadletsAreRev7EightChannelsThenIndexLatches) {
  // N = 8: 4-11 ADC, 12-19 pos, 20-27 PERIOD, 28-35 QTR1, 36-43 QTR5, 44-51 RUN, 52-59 INDEX_LATCH.
  const auto b = indexedBlock(60);
  FeedbackRaw fb;
  ASSERT_EQ(decodePetmocoBlock(b.data(), b.size(), fb), CodecError::kOk);
  EXPECT_EQ(fb.num_channels, 8);
  EXPECT_TRUE(fb.has_index_latch);
  for (int ch = 0; ch < 8; ++ch) {
    const auto& c = fb.channel[static_cast<std::size_t>(ch)];
    const std::uint32_t base = 0xA5000000u + static_cast<std::uint32_t>(ch);
    EXPECT_EQ(c.adc, base + 4);
    EXPECT_EQ(c.position, base + 12);
    EXPECT_EQ(c.period, base + 20);
    EXPECT_EQ(c.qtr1, base + 28);
    EXPECT_EQ(c.qtr5, base + 36);
    EXPECT_EQ(c.run, base + 44);
    EXPECT_EQ(c.index_latch, base + 52);
  }
}

TEST(PetmocoBlock, EncodeReproducesTheBytesItDecoded) {
  const auto b = indexedBlock(60);
  FeedbackRaw fb;
  ASSERT_EQ(decodePetmocoBlock(b.data(), b.size(), fb), CodecError::kOk);
  std::uint8_t out[240];
  const EncodeResult r = encodePetmocoBlock(out, sizeof(out), fb);
  ASSERT_TRUE(r);
  EXPECT_EQ(std::vector<std::uint8_t>(out, out + r.size), b);
  EXPECT_EQ(encodePetmocoBlock(out, 239, fb).error, CodecError::kBufferTooSmall);
}

TEST(Rev7Block, EncodeDecodeRoundTripForEveryChannelCount) {
  for (int n = 1; n <= 8; ++n) {
    const auto b = indexedBlock(rev7BlockQuadlets(n));
    FeedbackRaw fb;
    ASSERT_EQ(decodeRev7Block(b.data(), b.size(), n, fb), CodecError::kOk) << n;
    std::vector<std::uint8_t> out(b.size());
    const EncodeResult r = encodeRev7Block(out.data(), out.size(), fb, n);
    ASSERT_TRUE(r);
    EXPECT_EQ(out, b) << n;
  }
  EXPECT_EQ(rev7BlockQuadlets(4), 28u);
  EXPECT_EQ(rev7BlockQuadlets(8), 52u);
}

TEST(Rev7Block, WrongSizesAndCountsGiveErrors) {
  const auto b = indexedBlock(60);
  FeedbackRaw fb;
  EXPECT_EQ(decodeRev7Block(b.data(), 4 * 52 - 4, 8, fb), CodecError::kTooShort);
  EXPECT_EQ(decodeRev7Block(b.data(), 4 * 52 + 4, 8, fb), CodecError::kBadLength);
  EXPECT_EQ(decodeRev7Block(b.data(), 4 * 52 + 1, 8, fb), CodecError::kBadLength);
  EXPECT_EQ(decodeRev7Block(b.data(), b.size(), 0, fb), CodecError::kBadArgument);
  EXPECT_EQ(decodeRev7Block(b.data(), b.size(), 9, fb), CodecError::kBadArgument);
  EXPECT_EQ(decodeRev7Block(nullptr, 0, 4, fb), CodecError::kTooShort);
  EXPECT_EQ(decodePetmocoBlock(b.data(), 236, fb), CodecError::kTooShort);
  EXPECT_EQ(decodePetmocoBlock(b.data(), 4 * 52, fb), CodecError::kTooShort);
  std::vector<std::uint8_t> longer(244);
  EXPECT_EQ(decodePetmocoBlock(longer.data(), longer.size(), fb), CodecError::kBadLength);
  std::uint8_t out[8];
  EXPECT_EQ(encodeRev7Block(out, sizeof(out), fb, 4).error, CodecError::kBufferTooSmall);
  EXPECT_EQ(encodeRev7Block(out, sizeof(out), fb, 0).error, CodecError::kBadArgument);
}

TEST(IndexLatch, FieldsSitWhereTheSpecSays) {
  // {index_count[3:0] in [31:28], 2'b00, dir [25], overflow [24], count [23:0]}.
  const IndexLatch a = decodeIndexLatch(0xA2800123u);
  EXPECT_EQ(a.index_count, 0xA);
  EXPECT_TRUE(a.direction);
  EXPECT_FALSE(a.overflow);
  EXPECT_EQ(a.count, 0x800123u);
  const IndexLatch b = decodeIndexLatch(0x01FFFFFFu);
  EXPECT_EQ(b.index_count, 0);
  EXPECT_FALSE(b.direction);
  EXPECT_TRUE(b.overflow);
  EXPECT_EQ(b.count, 0xFFFFFFu);
  EXPECT_EQ(encodeIndexLatch(a), 0xA2800123u);
  EXPECT_EQ(encodeIndexLatch(b), 0x01FFFFFFu);
  // Bits 27:26 are zero on encode whatever was decoded.
  EXPECT_EQ(encodeIndexLatch(decodeIndexLatch(0x0C000000u)), 0u);
}

TEST(Position, CountIsOffsetByMidRangeAndIgnoresOverflow) {
  EXPECT_EQ(positionCounts(0x00800000u), 0);
  EXPECT_EQ(positionCounts(0x007FFFFFu), -1);
  EXPECT_EQ(positionCounts(0x01800005u), 5);
  EXPECT_EQ(positionCounts(0x00000000u), -0x800000);
  EXPECT_EQ(positionCounts(0x00FFFFFFu), 0x7FFFFF);
}

TEST(WriteBlock, DacQuadletAndRoundTrip) {
  // DAC quadlet: [31] valid, [30] collect, [27:24] board id, [15:0] DAC.
  EXPECT_EQ(makeDacQuadlet(true, false, 3, 0x1234), 0x83001234u);
  EXPECT_EQ(makeDacQuadlet(false, true, 0xF, 0xFFFF), 0x4F00FFFFu);
  WriteBlockRaw w;
  w.num_channels = 8;
  for (int ch = 0; ch < 8; ++ch)
    w.dac[static_cast<std::size_t>(ch)] =
        makeDacQuadlet(true, false, 0, static_cast<std::uint16_t>(0x8000 + ch));
  w.control = 0x000C0000u;
  std::uint8_t buf[64];
  const EncodeResult r = encodeRev7WriteBlock(buf, sizeof(buf), w);
  ASSERT_TRUE(r);
  EXPECT_EQ(r.size, 36u);  // 8 DAC + 1 control: 62-byte BWRITE datagram with the 26-byte overhead
  EXPECT_EQ(r.size + kBlockWriteOverhead, 62u);
  EXPECT_EQ(loadBe32(buf + 32), 0x000C0000u);
  WriteBlockRaw back;
  ASSERT_EQ(decodeRev7WriteBlock(buf, r.size, 8, back), CodecError::kOk);
  EXPECT_EQ(back.dac, w.dac);
  EXPECT_EQ(back.control, w.control);
  EXPECT_EQ(decodeRev7WriteBlock(buf, r.size - 4, 8, back), CodecError::kTooShort);
}

TEST(Registers, IpAddressRegisterHoldsTheFirstOctetInTheLowByte) {
  // Rev 7 firmware (EthernetIO.v): 169.254.0.100 is stored as 0x6400FEA9.
  EXPECT_EQ(ipAddressRegisterValue(0xA9FE0064u), 0x6400FEA9u);
  EXPECT_EQ(ipAddressRegisterValue(0x7F000001u), 0x0100007Fu);
  EXPECT_EQ(channelAddress(1, enc_reg::kData), 0x0015);
  EXPECT_EQ(channelAddress(8, enc_reg::kPeriod), 0x0086);
}

}  // namespace
}  // namespace petmoco::proto
