// SPDX-License-Identifier: MIT
// decodeFeedback on hand-built 60-quadlet blocks: offsets and bit fields from docs/registers.md,
// expected values derived by hand from the dVRK rules (AmpIO, jhu-cisst/mechatronics-software).
#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <cstdint>
#include <vector>

#include "petmoco/board/feedback.hpp"
#include "support/alloc_counter.hpp"

namespace petmoco::board {
namespace {

constexpr double kT = 1.0 / 49.152e6;

/// A block as the board sends it: 60 big-endian quadlets, placed by the table of
/// docs/registers.md ("Real-time block"), not by rt_block.hpp.
struct Block {
  std::array<std::uint8_t, 240> bytes{};
  void set(int quadlet, std::uint32_t v) {
    const auto at = static_cast<std::size_t>(4 * quadlet);
    bytes[at] = static_cast<std::uint8_t>(v >> 24);
    bytes[at + 1] = static_cast<std::uint8_t>(v >> 16);
    bytes[at + 2] = static_cast<std::uint8_t>(v >> 8);
    bytes[at + 3] = static_cast<std::uint8_t>(v);
  }
  // ch is 1..8.
  void position(int ch, std::uint32_t v) { set(12 + ch - 1, v); }
  void period(int ch, std::uint32_t v) { set(20 + ch - 1, v); }
  void qtr1(int ch, std::uint32_t v) { set(28 + ch - 1, v); }
  void qtr5(int ch, std::uint32_t v) { set(36 + ch - 1, v); }
  void run(int ch, std::uint32_t v) { set(44 + ch - 1, v); }
  void latch(int ch, std::uint32_t v) { set(52 + ch - 1, v); }
};

/// An idle channel as after reset (docs/registers.md reset values).
void idleChannel(Block& b, int ch) {
  b.position(ch, 0x00800000);
  b.period(ch, 0x8BFFFFFF);
  b.qtr1(ch, 0x83FFFFFF);
  b.qtr5(ch, 0x83FFFFFF);
  b.run(ch, 0);
  b.latch(ch, 0);
}

TEST(FeedbackDecode, HeaderFieldsFromStatusAndTimestamp) {
  Block b;
  for (int ch = 1; ch <= 8; ++ch) idleChannel(b, ch);
  b.set(0, 49151);  // 1 ms minus one tick
  // 8 channels, board 2, watchdog timeout, power (+ supply good), relay (+ feedback), amps 1 and 3.
  b.set(1, 0x80000000u | 0x02000000u | 0x00800000u | 0x000C0000u | 0x00030000u | 0x00000505u);
  b.set(2, 0xA5000000u);
  Feedback fb;
  ASSERT_EQ(decodeFeedback(b.bytes.data(), b.bytes.size(), {}, fb), ReadStatus::kOk);
  EXPECT_TRUE(fb.valid);
  EXPECT_EQ(fb.read_status, ReadStatus::kOk);
  EXPECT_EQ(fb.timestamp_ticks, 49151u);
  EXPECT_EQ(fb.num_channels_reported, 8);
  EXPECT_EQ(fb.board_id, 2);
  EXPECT_TRUE(fb.watchdog_timeout);
  EXPECT_TRUE(fb.power_enabled);
  EXPECT_TRUE(fb.relay_on);
  EXPECT_EQ(fb.amp_enable, 0x5);
  EXPECT_EQ(fb.digital_in, 0xA5000000u);
  for (const auto& c : fb.channel) {
    EXPECT_EQ(c.count, 0);
    EXPECT_FALSE(c.overflow);
    EXPECT_EQ(c.velocity_mm_s, 0.0);  // PERIOD overflow after reset
    EXPECT_TRUE(c.partial);
  }
}

TEST(FeedbackDecode, EachStatusFlagComesFromItsOwnBit) {
  // One STATUS bit at a time (docs/registers.md): power enable [18] (not supply good [19]), relay
  // on [16] (not relay feedback [17]), watchdog timeout [23] (not [22]); the board normally sets
  // the pairs together, so only single bits tell them apart.
  struct Case {
    std::uint32_t bit;
    bool watchdog, power, relay;
  };
  const Case cases[] = {{1u << 23, true, false, false},  {1u << 22, false, false, false},
                        {1u << 19, false, false, false}, {1u << 18, false, true, false},
                        {1u << 17, false, false, false}, {1u << 16, false, false, true}};
  for (const Case& k : cases) {
    Block b;
    for (int ch = 1; ch <= 8; ++ch) idleChannel(b, ch);
    b.set(1, 0x80000000u | k.bit);
    Feedback fb;
    ASSERT_EQ(decodeFeedback(b.bytes.data(), b.bytes.size(), {}, fb), ReadStatus::kOk);
    EXPECT_EQ(fb.watchdog_timeout, k.watchdog) << std::hex << k.bit;
    EXPECT_EQ(fb.power_enabled, k.power) << std::hex << k.bit;
    EXPECT_EQ(fb.relay_on, k.relay) << std::hex << k.bit;
    EXPECT_EQ(fb.amp_enable, 0) << std::hex << k.bit;
  }
}

TEST(FeedbackDecode, SignedCountsAroundMidRangeWithOverflowAndMm) {
  Block b;
  for (int ch = 1; ch <= 8; ++ch) idleChannel(b, ch);
  b.position(1, 0x00800000 + 1234);
  b.position(2, 0x01000000u | (0x00800000 - 16));  // overflow flag, -16 counts
  b.position(3, 0x00FFFFFF);                       // the largest count: +0x7FFFFF
  b.position(4, 0x00000000);                       // the smallest: -0x800000
  Feedback fb;
  ASSERT_EQ(decodeFeedback(b.bytes.data(), b.bytes.size(), {}, fb), ReadStatus::kOk);
  EXPECT_EQ(fb.channel[0].count, 1234);
  EXPECT_DOUBLE_EQ(fb.channel[0].position_mm, 1234.0 / 60.0);
  EXPECT_FALSE(fb.channel[0].overflow);
  EXPECT_EQ(fb.channel[1].count, -16);
  EXPECT_TRUE(fb.channel[1].overflow);
  EXPECT_EQ(fb.channel[2].count, 0x7FFFFF);
  EXPECT_EQ(fb.channel[3].count, -0x800000);

  FeedbackConfig config;
  config.counts_per_mm = 100.0;
  ASSERT_EQ(decodeFeedback(b.bytes.data(), b.bytes.size(), config, fb), ReadStatus::kOk);
  EXPECT_DOUBLE_EQ(fb.channel[0].position_mm, 12.34);
  EXPECT_DOUBLE_EQ(fb.channel[1].position_mm, -0.16);
}

TEST(FeedbackDecode, VelocityAccelerationAndPredictionFromTheTimingQuadlets) {
  Block b;
  for (int ch = 1; ch <= 8; ++ch) idleChannel(b, ch);
  // Channel 5 counts up: the last full cycle (4 counts) took 49152 ticks = 1 ms -> 4000 counts/s.
  // The newest quarter took 12000 ticks, the one four edges earlier 12576 (same edge, A up = 8).
  const std::uint32_t p = 49152, q1 = 12000, q5 = 12576, run = 1000;
  b.period(5, 0x40000000u | p);
  b.qtr1(5, 0x40000000u | (8u << 26) | q1);
  b.qtr5(5, 0x40000000u | (8u << 26) | q5);
  b.run(5, 0x40000000u | run);
  // Channel 6: the same cycle counting down.
  b.period(6, p);
  b.qtr1(6, (8u << 26) | q1);
  b.qtr5(6, (8u << 26) | q5);
  b.run(6, run);
  Feedback fb;
  ASSERT_EQ(decodeFeedback(b.bytes.data(), b.bytes.size(), {}, fb), ReadStatus::kOk);
  const ChannelFeedback& up = fb.channel[4];
  EXPECT_DOUBLE_EQ(up.velocity.velocity_cps, 4000.0);
  EXPECT_NEAR(up.velocity_mm_s, 4000.0 / 60.0, 1e-9);
  // By hand: the previous full cycle is p - q1 + q5 = 49728 ticks (4/49728T counts/s); the two
  // cycle averages are (q1 + q5)/2 = 12288 ticks apart.
  const double v_prev = 4.0 / (49728.0 * kT);
  const double accel = (4000.0 - v_prev) / (12288.0 * kT);
  EXPECT_NEAR(up.velocity.acceleration_cps2, accel, 1e-6 * accel);
  EXPECT_NEAR(up.acceleration_mm_s2, accel / 60.0, 1e-6 * accel / 60.0);
  // Predicted: the cycle average is centred p/2 in the past, RUN ticks have gone since its end.
  const double predicted = 4000.0 + accel * (p / 2.0 + run) * kT;
  EXPECT_NEAR(up.velocity.predicted_cps, predicted, 1e-6 * predicted);
  EXPECT_NEAR(up.predicted_mm_s, predicted / 60.0, 1e-6 * predicted / 60.0);
  const ChannelFeedback& down = fb.channel[5];
  EXPECT_DOUBLE_EQ(down.velocity.velocity_cps, -4000.0);
  EXPECT_NEAR(down.velocity.acceleration_cps2, -accel, 1e-6 * accel);
  EXPECT_NEAR(down.predicted_mm_s, -predicted / 60.0, 1e-6 * predicted / 60.0);
}

TEST(FeedbackDecode, DirectionChangeZeroesVelocityAndErrorBitsAreReported) {
  Block b;
  for (int ch = 1; ch <= 8; ++ch) idleChannel(b, ch);
  b.period(7, 0x40000000u | 0x20000000u | 49152);  // direction change: v = 0 (dVRK rule)
  b.period(8, 0x40000000u | 0x10000000u | 49152);  // encoder error: reported, v still computed
  Feedback fb;
  ASSERT_EQ(decodeFeedback(b.bytes.data(), b.bytes.size(), {}, fb), ReadStatus::kOk);
  EXPECT_TRUE(fb.channel[6].dir_change);
  EXPECT_EQ(fb.channel[6].velocity_mm_s, 0.0);
  EXPECT_EQ(fb.channel[6].predicted_mm_s, 0.0);
  EXPECT_TRUE(fb.channel[7].edge_error);
  EXPECT_DOUBLE_EQ(fb.channel[7].velocity.velocity_cps, 4000.0);
}

TEST(FeedbackDecode, IndexLatchFieldsFromQuadlets52To59) {
  Block b;
  for (int ch = 1; ch <= 8; ++ch) idleChannel(b, ch);
  // Index count 3, direction up, no overflow, latched at +3000 counts (one drum turn).
  b.latch(1, 0x30000000u | 0x02000000u | (0x00800000u + 3000));
  // Index count 15, direction down, overflow, latched at -1 count.
  b.latch(8, 0xF0000000u | 0x01000000u | 0x007FFFFFu);
  Feedback fb;
  ASSERT_EQ(decodeFeedback(b.bytes.data(), b.bytes.size(), {}, fb), ReadStatus::kOk);
  EXPECT_TRUE(fb.channel[0].index_latched);
  EXPECT_FALSE(fb.channel[1].index_latched);  // reset value 0: no index yet
  EXPECT_EQ(fb.channel[0].index_count, 3);
  EXPECT_TRUE(fb.channel[0].index_latch_direction);
  EXPECT_FALSE(fb.channel[0].index_latch_overflow);
  EXPECT_EQ(fb.channel[0].index_latch_count, 3000);
  EXPECT_DOUBLE_EQ(fb.channel[0].index_latch_mm, 50.0);
  EXPECT_EQ(fb.channel[7].index_count, 15);
  EXPECT_FALSE(fb.channel[7].index_latch_direction);
  EXPECT_TRUE(fb.channel[7].index_latch_overflow);
  EXPECT_EQ(fb.channel[7].index_latch_count, -1);
}

TEST(FeedbackDecode, WrongSizeIsABadBlockAndNotValid) {
  Block b;
  Feedback fb;
  fb.valid = true;
  EXPECT_EQ(decodeFeedback(b.bytes.data(), 208, {}, fb), ReadStatus::kBadBlock);  // Rev 7 size
  EXPECT_FALSE(fb.valid);
  EXPECT_EQ(fb.read_status, ReadStatus::kBadBlock);
  EXPECT_EQ(decodeFeedback(nullptr, 240, {}, fb), ReadStatus::kBadBlock);
}

TEST(FeedbackDecode, DoesNotAllocate) {
  Block b;
  for (int ch = 1; ch <= 8; ++ch) idleChannel(b, ch);
  b.period(1, 0x40000000u | 49152);
  Feedback fb;
  const std::uint64_t before = test::allocationCount();
  for (int i = 0; i < 1000; ++i) decodeFeedback(b.bytes.data(), b.bytes.size(), {}, fb);
  EXPECT_EQ(test::allocationCount() - before, 0u);
  // The counter itself works: a vector allocates.
  std::vector<int>* v = new std::vector<int>(4);
  EXPECT_GE(test::allocationCount() - before, 1u);
  delete v;
}

}  // namespace
}  // namespace petmoco::board
