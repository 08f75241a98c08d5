// SPDX-License-Identifier: MIT
// Directed tests of the encoder channel RTL alone, with expected values written by hand from
// docs/rtl.md (independent of the reference model).
#include <gtest/gtest.h>

#include <cstdint>

#include "Venc_channel.h"
#include "Venc_channel___024root.h"
#include "petmoco/plant/string_encoder.hpp"
#include "petmoco/rtl/rtl_sim.hpp"
#include "rtl_test_env.hpp"

namespace petmoco::test {
namespace {

constexpr int kDebounce = 9;
// A lasting raw change is sampled by the edge it was set before (s1), then s2, then N history
// edges, the filter output edge and the count edge: 2 + 9 + 1 + 1 = 13 edges.
constexpr int kEdgesToCount = 13;

class Channel {
 public:
  Channel() : sim_(11) {
    // Inputs start random in a Verilated model (randReset): drive every one before reset.
    top().enc_a_i = 0;
    top().enc_b_i = 0;
    top().enc_i_i = 0;
    top().load_i = 0;
    top().load_value_i = 0;
    top().ctrl_we_i = 0;
    top().ctrl_arm_i = 0;
    top().ctrl_clear_i = 0;
    sim_.reset(2);
    hold(20);  // arm: ArmCycles = 9 + 4 edges after reset
  }
  Venc_channel& top() { return sim_.top(); }
  void hold(int edges) {
    for (int i = 0; i < edges; ++i) sim_.tick();
  }
  void moveTo(std::int64_t position) { stepTo(position, 50); }
  /// Sets the lines to quadrature `position`, then holds them for `edges` edges: events are
  /// `edges` cycles apart, so the queue entry of the next one holds `edges` - 1.
  void stepTo(std::int64_t position, std::uint32_t edges) {
    const auto levels = plant::levelsAt(position, 0);
    top().enc_a_i = levels.a;
    top().enc_b_i = levels.b;
    for (std::uint32_t i = 0; i < edges; ++i) sim_.tick();
  }
  std::uint32_t count() { return top().enc_data_o & 0xFFFFFFu; }

 private:
  rtl::RtlSim<Venc_channel> sim_;
};

TEST(EncChannel, CountsReversalWithCurrentDirection) {
  Channel ch;
  // Forward 6 counts, back 4, forward 3: the count follows the position exactly. (The stock dVRK
  // EncQuad reads 0x800007, 0x800006, 0x800005, 0x800004 for the four reverse steps.)
  const std::int64_t path[] = {1, 2, 3, 4, 5, 6, 5, 4, 3, 2, 3, 4, 5};
  for (std::int64_t p : path) {
    ch.moveTo(p);
    EXPECT_EQ(ch.count(), 0x800000u + static_cast<std::uint32_t>(p)) << "position " << p;
  }
  EXPECT_EQ(ch.top().index_status_o >> 16, 0u);  // no errors
}

TEST(EncChannel, DebounceRejectsPulseShorterThanFilterLength) {
  Channel ch;
  ch.top().enc_a_i = 1;  // N-1 = 8 cycles high: never reaches the filter output
  ch.hold(kDebounce - 1);
  ch.top().enc_a_i = 0;
  ch.hold(40);
  EXPECT_EQ(ch.count(), 0x800000u);
  EXPECT_EQ(ch.top().qtr1_o, 0x83FFFFFFu);  // no event entered the queue
}

TEST(EncChannel, DebouncePassesPulseOfFilterLength) {
  Channel ch;
  ch.top().enc_a_i = 1;  // exactly N cycles high: up one count, then back down
  ch.hold(kDebounce);
  ch.top().enc_a_i = 0;
  ch.hold(kEdgesToCount - kDebounce);
  EXPECT_EQ(ch.count(), 0x800001u);
  ch.hold(kDebounce);
  EXPECT_EQ(ch.count(), 0x800000u);
}

TEST(EncChannel, CountChangesThirteenEdgesAfterRawChange) {
  Channel ch;
  ch.top().enc_a_i = 1;
  ch.hold(kEdgesToCount - 1);
  EXPECT_EQ(ch.count(), 0x800000u);
  ch.hold(1);
  EXPECT_EQ(ch.count(), 0x800001u);
}

TEST(EncChannel, SimultaneousAbChangeIsAnErrorAndLeavesCount) {
  Channel ch;
  ch.top().enc_a_i = 1;
  ch.top().enc_b_i = 1;  // 00 -> 11 in one sample
  ch.hold(40);
  EXPECT_EQ(ch.count(), 0x800000u);
  EXPECT_EQ(ch.top().index_status_o >> 15, (1u << 1) | 1u);  // error count 1, error flag
  EXPECT_EQ(ch.top().period_o & (1u << 28), 1u << 28);       // error within the last four
}

TEST(EncChannel, RunCountsCyclesBetweenEventsMinusOne) {
  Channel ch;
  ch.moveTo(1);  // moveTo holds 50 edges between changes
  ch.moveTo(2);
  // Two events 50 edges apart: QTR1 holds 49 (dVRK: "49 for edges 50 cycles apart"), direction
  // up, edge mask B rising (0b0100) for 10 -> 11.
  EXPECT_EQ(ch.top().qtr1_o, (1u << 30) | (0x4u << 26) | 49u);
}

TEST(EncChannel, OverflowIsStickyAndClearedByPreload) {
  Channel ch;
  ch.top().load_i = 1;
  ch.top().load_value_i = 0xFFFFFF;
  ch.hold(1);
  ch.top().load_i = 0;
  EXPECT_EQ(ch.top().enc_data_o, 0x00FFFFFFu);
  ch.moveTo(1);  // up one: wraps to 0 and sets overflow
  EXPECT_EQ(ch.top().enc_data_o, 0x01000000u);
  ch.moveTo(0);  // back down: count 0xFFFFFF, overflow stays
  EXPECT_EQ(ch.top().enc_data_o, 0x01FFFFFFu);
  ch.top().load_i = 1;
  ch.top().load_value_i = 0x123456;
  ch.hold(1);
  ch.top().load_i = 0;
  EXPECT_EQ(ch.top().enc_data_o, 0x00123456u);
  EXPECT_EQ(ch.top().enc_load_o, 0x00123456u);
}

TEST(EncChannel, IndexLatchesCountAndHomingPreloads) {
  Channel ch;
  ch.moveTo(1);
  ch.moveTo(2);
  ch.moveTo(3);
  ch.top().enc_i_i = 1;
  ch.hold(40);
  ch.top().enc_i_i = 0;
  ch.hold(40);
  // Latched at count 0x800003, direction up, no overflow; one index seen.
  EXPECT_EQ(ch.top().index_latch_o, (1u << 28) | (1u << 25) | 0x800003u);
  EXPECT_EQ(ch.top().index_status_o & 0x1Fu, 0x11u);  // valid, count 1
  // Arm homing with preload 0x000100: the next index loads the count and disarms.
  ch.top().load_i = 1;
  ch.top().load_value_i = 0x000100;
  ch.hold(1);
  ch.top().load_i = 0;
  ch.top().ctrl_we_i = 1;
  ch.top().ctrl_arm_i = 1;
  ch.hold(1);
  ch.top().ctrl_we_i = 0;
  ch.top().ctrl_arm_i = 0;
  EXPECT_EQ(ch.top().index_status_o & 0x300u, 0x100u);  // armed, not homed
  ch.moveTo(4);
  ch.top().enc_i_i = 1;
  ch.hold(40);
  EXPECT_EQ(ch.count(), 0x000100u);
  EXPECT_EQ(ch.top().index_status_o & 0x300u, 0x200u);  // homed, disarmed
  EXPECT_EQ(ch.top().index_latch_o, (2u << 28) | (1u << 25) | 0x000101u);
}

// An INDEX_STATUS write with bit 0 (clear) clears the homed flag, the index count and valid flag
// and the errors (docs/rtl.md section 4); bit 8 = 0 leaves homing disarmed.
TEST(EncChannel, ClearAfterHomingClearsHomedAndTheIndexCount) {
  Channel ch;
  ch.top().ctrl_we_i = 1;
  ch.top().ctrl_arm_i = 1;
  ch.hold(1);
  ch.top().ctrl_we_i = 0;
  ch.top().ctrl_arm_i = 0;
  ch.moveTo(1);
  ch.top().enc_i_i = 1;
  ch.hold(40);
  ch.top().enc_i_i = 0;
  ch.hold(40);
  ASSERT_EQ(ch.top().index_status_o & 0x31Fu, 0x211u);  // homed, disarmed, valid, one index
  ch.top().ctrl_we_i = 1;
  ch.top().ctrl_clear_i = 1;
  ch.hold(1);
  ch.top().ctrl_we_i = 0;
  ch.top().ctrl_clear_i = 0;
  ch.hold(2);
  EXPECT_EQ(ch.top().index_status_o & 0x31Fu, 0u) << hex(ch.top().index_status_o);
}

// PERIOD (docs/rtl.md section 5) is the sum q1..q4 while it fits in 26 bits; a sum above 0x3FFFFFF
// sets the overflow bit [31] and saturates the value. Exactly 0x3FFFFFF still fits (no overflow);
// one more cycle overflows. Random motion never hits the boundary: the four intervals are placed
// by hand (about 2^26 cycles of simulation).
TEST(EncChannel, PeriodAtExactlyMax26FitsAndOneMoreOverflows) {
  constexpr std::uint32_t kMax26 = 0x3FFFFFF;
  constexpr std::uint32_t kQa = 99;  // the oldest of the four, replaced by the fifth
  constexpr std::uint32_t kQb = 0x1000000;
  constexpr std::uint32_t kQc = 0x1000000;
  constexpr std::uint32_t kQd = kMax26 - kQa - kQb - kQc;
  Channel ch;
  std::int64_t p = 0;
  ch.stepTo(++p, kQa + 1);  // event 0 (its interval from reset is q5 later)
  std::uint32_t sum = 0;    // QTR1 after each event: the intervals as the channel measured them
  for (std::uint32_t q : {kQb, kQc, kQd}) {
    ch.stepTo(++p, q + 1);
    sum += ch.top().qtr1_o & kMax26;
  }
  ch.stepTo(++p, 50);  // event 4: q1..q4 = kQd, kQc, kQb, kQa
  sum += ch.top().qtr1_o & kMax26;
  ASSERT_EQ(sum, kMax26) << "the intervals did not land as placed";
  // ovf 0 | dir 1 | no reversal | no error | not partial | 0 | 0x3FFFFFF
  EXPECT_EQ(ch.top().period_o, (1u << 30) | kMax26) << hex(ch.top().period_o);
  ch.hold(static_cast<int>(kQa + 2 - 50));  // event 5 comes kQa + 2 edges after event 4
  ch.stepTo(++p, 50);                       // q1..q4 = kQa + 1, kQd, kQc, kQb: one over
  ASSERT_EQ(ch.top().qtr1_o & kMax26, kQa + 1);
  EXPECT_EQ(ch.top().period_o, (1u << 31) | (1u << 30) | kMax26) << hex(ch.top().period_o);
}

// The 24-bit count wraps both ways and sets the sticky overflow flag only on the wrap itself
// (docs/rtl.md section 3): one step short of either end leaves it clear.
TEST(EncChannel, OverflowSetsOnTheWrapItselfInBothDirections) {
  Channel ch;
  ch.top().load_i = 1;
  ch.top().load_value_i = 0x000001;
  ch.hold(1);
  ch.top().load_i = 0;
  ch.moveTo(-1);  // 1 -> 0: no wrap
  EXPECT_EQ(ch.top().enc_data_o, 0x00000000u);
  ch.moveTo(-2);  // 0 -> 0xFFFFFF: wraps
  EXPECT_EQ(ch.top().enc_data_o, 0x01FFFFFFu);
  ch.top().load_i = 1;
  ch.top().load_value_i = 0xFFFFFE;
  ch.hold(1);
  ch.top().load_i = 0;
  ch.moveTo(-1);  // 0xFFFFFE -> 0xFFFFFF: no wrap
  EXPECT_EQ(ch.top().enc_data_o, 0x00FFFFFFu);
  ch.moveTo(0);  // wraps to 0
  EXPECT_EQ(ch.top().enc_data_o, 0x01000000u);
}

// The error counter (INDEX_STATUS [31:16]) saturates at 0xFFFF (docs/rtl.md section 3).
TEST(EncChannel, ErrorCounterSaturatesAt0xFFFF) {
  Channel ch;
  bool level = false;
  for (int k = 0; k < 0xFFFF; ++k) {
    level = !level;
    ch.top().enc_a_i = level;  // both lines change in one sample: one error each time
    ch.top().enc_b_i = level;
    ch.hold(12);
  }
  ch.hold(20);
  ASSERT_EQ(ch.top().index_status_o >> 16, 0xFFFFu);
  for (int k = 0; k < 3; ++k) {
    level = !level;
    ch.top().enc_a_i = level;
    ch.top().enc_b_i = level;
    ch.hold(20);
  }
  EXPECT_EQ(ch.top().index_status_o >> 16, 0xFFFFu);
  EXPECT_EQ(ch.count(), 0x800000u);
}

}  // namespace
}  // namespace petmoco::test
