// SPDX-License-Identifier: MIT
// Directed tests of the encoder channel model; every expected value is derived by hand from
// docs/rtl.md (derivations in the comments).
#include "petmoco/model/enc_channel.hpp"

#include <gtest/gtest.h>

#include <cstdint>
#include <random>

#include "channel_driver.hpp"
#include "petmoco/error.hpp"

namespace petmoco::model {
namespace {

using test::ChannelDriver;

constexpr int kN = 9;  // default DebounceLen and IndexDebounceLen
// Edge (0 = the sampling edge) at which a new level is in filt_q: s1 (0), s2 (1), hist[0] (2),
// hist all N ones (N+1), filt (N+2).
constexpr int kFiltEdge = kN + 2;
// Edge at which the count and the edge-timing queue take it: a_f_q != a_p_q only from then.
constexpr int kCountEdge = kN + 3;
constexpr int kArmCycles = kN + 4;  // max(9, 9) + 4
constexpr int kHold = 20;           // > kCountEdge + 1: every move below has settled
constexpr std::uint32_t kMid = 0x800000;

// A driver past the arming period with A = B = I = 0.
ChannelDriver armedDriver() {
  ChannelDriver d;
  d.step(kArmCycles);
  return d;
}

TEST(EncChannel, ResetValuesMatchTheSpec) {
  ChannelDriver d;
  // §6 with every register at its reset value: preload = count = 0x800000, ovf 0.
  EXPECT_EQ(d.ch().encLoad(), 0x00800000u);
  EXPECT_EQ(d.ch().encData(), 0x00800000u);
  // Queue entries reset to {Max26, ovf 1, dir 0, err 0, mask 0}: sum = 4*Max26 > Max26 -> [31];
  // ev_cnt 0 < 5 -> partial [27]; [25:0] = min(sum, Max26) = 0x3FFFFFF.
  EXPECT_EQ(d.ch().period(), 0x8BFFFFFFu);
  EXPECT_EQ(d.ch().qtr1(), 0x83FFFFFFu);
  EXPECT_EQ(d.ch().qtr5(), 0x83FFFFFFu);  // not the stock 0x43FFFFFF
  EXPECT_EQ(d.ch().run(), 0u);
  EXPECT_EQ(d.ch().indexLatch(), 0u);
  EXPECT_EQ(d.ch().indexStatus(), 0u);
  EXPECT_EQ(d.ch().reg(4), 0x00800000u);
  EXPECT_EQ(d.ch().reg(9), 0x83FFFFFFu);
  for (int off : {0, 1, 2, 3, 8, 13, 14, 15}) EXPECT_EQ(d.ch().reg(off), 0u) << off;
}

TEST(EncChannel, SynchronousResetRestoresResetValues) {
  ChannelDriver d = armedDriver();
  for (int p = 1; p <= 7; ++p) d.moveTo(p, kHold);
  d.ctrl(0x100);
  d.step();
  d.load(0x123456);
  d.step();
  ASSERT_NE(d.ch().encData(), kMid);
  d.reset();
  EXPECT_EQ(d.ch().encLoad(), 0x00800000u);
  EXPECT_EQ(d.ch().encData(), 0x00800000u);
  EXPECT_EQ(d.ch().period(), 0x8BFFFFFFu);
  EXPECT_EQ(d.ch().qtr1(), 0x83FFFFFFu);
  EXPECT_EQ(d.ch().qtr5(), 0x83FFFFFFu);
  EXPECT_EQ(d.ch().run(), 0u);
  EXPECT_EQ(d.ch().indexLatch(), 0u);
  EXPECT_EQ(d.ch().indexStatus(), 0u);
  EXPECT_EQ(d.st().arm, 0);
}

TEST(EncChannel, RejectsInvalidFilterLength) {
  EXPECT_THROW(EncChannel(EncChannelParams{0, 9}), ConfigError);
  EXPECT_THROW(EncChannel(EncChannelParams{9, 33}), ConfigError);
  EXPECT_EQ(EncChannel(EncChannelParams{3, 7}).armCycles(), 11);  // max(3, 7) + 4
}

TEST(EncChannel, LinesHighAtResetNeitherCountNorRaiseAnError) {
  ChannelDriver d;
  d.setLines(true, true);
  d.setIndex(true);
  // filt_q rises at edge N+2 = 11 (steps 1..12 from reset, step 1 = edge 0); a_p_q follows one
  // edge later; armed only after ArmCycles = 13 steps, when a_f_q == a_p_q already.
  d.step(200);
  EXPECT_EQ(d.ch().encData(), kMid);
  EXPECT_EQ(d.st().ev_cnt, 0u);
  EXPECT_EQ(d.st().err_cnt, 0u);
  EXPECT_EQ(d.st().idx_cnt, 0u);
  // INDEX_STATUS shows the filtered levels: i_f [7], b_f [6], a_f [5].
  EXPECT_EQ(d.ch().indexStatus(), 0xE0u);
}

TEST(EncChannel, ArmingCoversTheLongerFilterWhenTheLengthsDiffer) {
  // ArmCycles = max(N_ab, N_i) + 4. A line high from reset reaches filt_q at edge N + 2 (the
  // first step is edge 0) and a_p_q one edge later, i.e. after N + 4 steps; the channel is armed
  // after ArmCycles >= N + 4 steps, so it never sees a change. Check both orders of lengths.
  for (const EncChannelParams params : {EncChannelParams{2, 9}, EncChannelParams{9, 2},
                                        EncChannelParams{1, 1}, EncChannelParams{32, 3}}) {
    ChannelDriver d(params);
    d.setLines(true, true);
    d.setIndex(true);
    d.step(100);
    EXPECT_EQ(d.st().ev_cnt, 0u) << params.debounce_len << "/" << params.index_debounce_len;
    EXPECT_EQ(d.st().idx_cnt, 0u);
    EXPECT_EQ(d.ch().encData(), kMid);
    // And a real edge after arming still counts, N + 3 edges after it is first sampled.
    d.setLines(false, true);  // state 2 -> 3: A falls, forward
    d.step(params.debounce_len + 3);
    EXPECT_EQ(d.ch().encData(), kMid);
    d.step();
    EXPECT_EQ(d.ch().encData(), kMid + 1);
  }
}

TEST(EncChannel, DebounceRejectsAPulseOfNMinusOneCycles) {
  ChannelDriver d = armedDriver();
  // A high for N-1 = 8 edges: s2_q is high for 8 consecutive edges, so hist_q never holds N ones.
  d.setLines(true, false);
  d.step(kN - 1);
  d.setLines(false, false);
  for (int i = 0; i < 40; ++i) {
    d.step();
    ASSERT_FALSE(d.st().fa.filt) << "edge " << i;
  }
  EXPECT_EQ(d.ch().encData(), kMid);
  EXPECT_EQ(d.st().ev_cnt, 0u);
}

TEST(EncChannel, DebouncePassesAPulseOfNCycles) {
  ChannelDriver d = armedDriver();
  // A high for N = 9 edges: hist_q is all ones for one edge, so filt_q rises at edge N+2 and falls
  // N edges later (N zeros again); the count goes +1 (0 -> 1, A up with B low) then -1.
  d.setLines(true, false);
  d.step(kN);
  d.setLines(false, false);
  int high_edges = 0;
  bool saw_up = false;
  for (int i = kN; i < 60; ++i) {
    d.step();
    if (d.st().fa.filt) {
      ++high_edges;
      if (high_edges == 1) {
        EXPECT_EQ(i, kFiltEdge) << "filt_q rises at edge N+2";
      }
    }
    if (d.count() == kMid + 1) saw_up = true;
  }
  EXPECT_EQ(high_edges, kN);
  EXPECT_TRUE(saw_up);
  EXPECT_EQ(d.count(), kMid);
  EXPECT_EQ(d.st().ev_cnt, 2u);
  EXPECT_EQ(d.st().err_cnt, 0u);
}

TEST(EncChannel, LatencyFromRawChangeToCountIsNPlusThreeEdges) {
  ChannelDriver d = armedDriver();
  d.setPosition(1);  // A rises
  // Edges 0..N+1 (N+2 = 11 steps): filt_q still 0.
  d.step(kFiltEdge);
  EXPECT_FALSE(d.st().fa.filt);
  d.step();  // edge N+2: filt_q = 1, the count has not moved (a_p_q is still 0)
  EXPECT_TRUE(d.st().fa.filt);
  EXPECT_EQ(d.count(), kMid);
  EXPECT_EQ(d.ch().indexStatus() & 0x20u, 0x20u);  // a_f shows in INDEX_STATUS [5]
  d.step();                                        // edge N+3: the event
  EXPECT_EQ(d.count(), kMid + 1);
  static_assert(kCountEdge == 12, "9-long filters: 12 cycles, 244 ns from the sampling edge");
}

TEST(EncChannel, CountsX4ForwardAndBackward) {
  ChannelDriver d = armedDriver();
  // Position p -> count 0x800000 + p, one count per edge of A or B.
  for (int p = 1; p <= 12; ++p) {
    d.moveTo(p, kHold);
    ASSERT_EQ(d.count(), kMid + static_cast<std::uint32_t>(p));
    ASSERT_TRUE(d.st().dir);
  }
  for (int p = 11; p >= -5; --p) {
    d.moveTo(p, kHold);
    ASSERT_EQ(d.count(), static_cast<std::uint32_t>(static_cast<int>(kMid) + p));
    ASSERT_FALSE(d.st().dir);
  }
  EXPECT_EQ(d.st().err_cnt, 0u);
  EXPECT_FALSE(d.st().ovf);
}

TEST(EncChannel, FirstEdgeAfterAReversalCountsTheRightWay) {
  ChannelDriver d = armedDriver();
  // Hand sequence. Stock EncQuad: count += dir_q (the previous edge's direction), so
  //   positions 1 2 3 4 | 3 2 1 | 2 3
  //   stock     1 2 3 4 | 5 4 3 | 2 3   (the first reversed edge counts +1: off by 2)
  //   spec      1 2 3 4 | 3 2 1 | 2 3   (count uses dir_now = a_f ^ b_p of this edge)
  const int positions[] = {1, 2, 3, 4, 3, 2, 1, 2, 3};
  const int spec[] = {1, 2, 3, 4, 3, 2, 1, 2, 3};
  const bool dir_after[] = {true, true, true, true, false, false, false, true, true};
  for (int i = 0; i < 9; ++i) {
    d.moveTo(positions[i], kHold);
    EXPECT_EQ(d.count(), kMid + static_cast<std::uint32_t>(spec[i])) << "step " << i;
    EXPECT_EQ(d.st().dir, dir_after[i]) << "step " << i;
    // RUN [30] shows dir_q.
    EXPECT_EQ((d.ch().run() >> 30) & 1u, dir_after[i] ? 1u : 0u);
  }
}

TEST(EncChannel, IllegalTransitionSetsErrorAndLeavesCount) {
  ChannelDriver d = armedDriver();
  d.moveTo(1, kHold);  // count +1, dir 1
  // From state 1 (A=1,B=0) to state 3 (A=0,B=1): both lines change in one filtered sample.
  d.setLines(false, true);
  d.step(kHold);
  EXPECT_EQ(d.count(), kMid + 1);
  EXPECT_TRUE(d.st().dir);  // unchanged
  EXPECT_TRUE(d.st().err_flag);
  EXPECT_EQ(d.st().err_cnt, 1u);
  // INDEX_STATUS: err_cnt 1 [31:16], err_flag [15], b_f [6] -> 0x00018040.
  EXPECT_EQ(d.ch().indexStatus(), 0x00018040u);
  // The queue entry of the illegal event: ev_dir = dir_q = 1, err 1, mask = {a_up 0, b_up 1,
  // a_dn 1, b_dn 0} = 0b0110, val = kHold - 1 = 19 (events kHold edges apart).
  EXPECT_EQ(d.ch().qtr1(), 0x40000000u | (0x6u << 26) | 19u);
  // Clear (INDEX_STATUS write bit 0) clears both.
  d.ctrl(0x1);
  d.step();
  EXPECT_FALSE(d.st().err_flag);
  EXPECT_EQ(d.st().err_cnt, 0u);
}

TEST(EncChannel, ClearWinsOverASimultaneousError) {
  ChannelDriver d = armedDriver();
  d.setLines(true, true);  // illegal from state 0; event at edge N+3
  d.step(kCountEdge);
  d.ctrl(0x1);
  d.step();  // edge N+3: the illegal event and the clear together
  EXPECT_FALSE(d.st().err_flag);
  EXPECT_EQ(d.st().err_cnt, 0u);
  EXPECT_EQ(d.st().ev_cnt, 1u);  // the queue still took the event
  EXPECT_TRUE(d.st().q[0].err);
}

TEST(EncChannel, ErrorCounterSaturatesAt0xFFFF) {
  ChannelDriver d = armedDriver();
  // Toggle (0,0) <-> (1,1): every toggle is one illegal event (each level held kN + 1 edges, long
  // enough to pass the filter). 0xFFFF + 100 toggles.
  const int toggles = 0xFFFF + 100;
  for (int i = 0; i < toggles; ++i) {
    const bool level = (i % 2) == 0;
    d.setLines(level, level);
    d.step(kN + 1);
    if (i == 0xFFFF - 2) {
      d.step(kCountEdge);
      EXPECT_EQ(d.st().err_cnt, 0xFFFEu);  // 65534 illegal events so far
    }
  }
  d.step(kHold);
  EXPECT_EQ(d.st().err_cnt, 0xFFFFu);
  EXPECT_EQ(d.ch().indexStatus() >> 16, 0xFFFFu);
  EXPECT_EQ(d.count(), kMid);
}

TEST(EncChannel, WrapUpAndDownSetsStickyOverflowAndPreloadClearsIt) {
  ChannelDriver d = armedDriver();
  d.load(0xFFFFFF);
  d.step();
  EXPECT_EQ(d.ch().encData(), 0x00FFFFFFu);
  EXPECT_EQ(d.ch().encLoad(), 0x00FFFFFFu);
  d.moveTo(1, kHold);  // +1: 0xFFFFFF -> 0x000000, ovf
  EXPECT_EQ(d.ch().encData(), 0x01000000u);
  d.moveTo(0, kHold);  // -1: 0x000000 -> 0xFFFFFF, ovf stays (sticky)
  EXPECT_EQ(d.ch().encData(), 0x01FFFFFFu);
  d.moveTo(1, kHold);  // +1 again: 0x000000, still 1
  EXPECT_EQ(d.ch().encData(), 0x01000000u);
  d.moveTo(2, kHold);  // 0x000001, still 1
  EXPECT_EQ(d.ch().encData(), 0x01000001u);
  d.load(0x000000);  // preload clears ovf
  d.step();
  EXPECT_EQ(d.ch().encData(), 0x00000000u);
  d.moveTo(1, kHold);  // down from 0: 2 -> 1 is backward: 0x000000 -> 0xFFFFFF, ovf
  EXPECT_EQ(d.ch().encData(), 0x01FFFFFFu);
  d.load(0xFF123456u);  // only [23:0] is used
  d.step();
  EXPECT_EQ(d.ch().encData(), 0x00123456u);
  EXPECT_EQ(d.ch().encLoad(), 0x00123456u);
}

TEST(EncChannel, PreloadInTheSameCycleAsAnEdgeWins) {
  ChannelDriver d = armedDriver();
  d.setPosition(1);
  d.step(kCountEdge);  // edges 0..N+2
  d.load(0x400000);
  d.step();  // edge N+3: the edge and the write; 1. (load) has priority over 3. (legal)
  EXPECT_EQ(d.ch().encData(), 0x00400000u);
  EXPECT_TRUE(d.st().dir);       // dir_q still takes dir_now on the legal edge
  EXPECT_EQ(d.st().ev_cnt, 1u);  // and the queue takes the event
  // One cycle earlier instead: load, then the edge counts from the loaded value.
  ChannelDriver e = armedDriver();
  e.setPosition(1);
  e.step(kCountEdge - 1);
  e.load(0x400000);
  e.step();
  e.step();
  EXPECT_EQ(e.ch().encData(), 0x00400001u);
}

TEST(EncChannel, IndexLatchesCountDirOverflowAndCounts) {
  ChannelDriver d = armedDriver();
  for (int p = 1; p <= 5; ++p) d.moveTo(p, kHold);  // count 0x800005, dir 1
  d.setIndex(true);
  d.step(kCountEdge);
  EXPECT_EQ(d.st().idx_cnt, 0u);
  d.step();  // edge N+3: idx_rise
  // INDEX_LATCH = {idx_cnt 1, 00, dir 1, ovf 0, 0x800005}
  EXPECT_EQ(d.ch().indexLatch(), 0x10000000u | (1u << 25) | 0x800005u);
  // INDEX_STATUS = i_f [7], a_f [5] (state 5 = A high, B low), idx_valid [4], idx_cnt 1.
  EXPECT_EQ(d.ch().indexStatus(), 0x80u | 0x20u | 0x10u | 0x1u);
  d.setIndex(false);
  d.step(kHold);
  // Index count wraps at 16: 16 more pulses -> 17 mod 16 = 1.
  for (int i = 0; i < 16; ++i) {
    d.setIndex(true);
    d.step(kHold);
    d.setIndex(false);
    d.step(kHold);
  }
  EXPECT_EQ(d.st().idx_cnt, 1u);
  EXPECT_EQ(d.ch().indexLatch() >> 28, 1u);
}

TEST(EncChannel, IndexLatchTakesTheCountBeforeASimultaneousEdge) {
  ChannelDriver d = armedDriver();
  for (int p = 1; p <= 3; ++p) d.moveTo(p, kHold);  // 0x800003
  d.setPosition(4);  // same filter length: the edge and the index rise in the same cycle
  d.setIndex(true);
  d.step(kHold);
  EXPECT_EQ(d.count(), 0x800004u);
  EXPECT_EQ(d.st().latch_count, 0x800003u);
  // Backward with overflow set: latch shows dir 0 and ovf 1 of the cycle before the next edge.
  d.setIndex(false);
  d.load(0);
  d.step(kHold);
  d.moveTo(3, kHold);  // 0 -> 0xFFFFFF, ovf 1, dir 0
  d.setIndex(true);
  d.step(kHold);
  EXPECT_EQ(d.ch().indexLatch(), 0x20000000u | (1u << 24) | 0xFFFFFFu);
}

TEST(EncChannel, HomingPreloadsAtTheFirstIndexThenDisarms) {
  ChannelDriver d = armedDriver();
  d.load(0x000100);  // preload_q = count_q = 0x100
  d.step();
  for (int p = 1; p <= 5; ++p) d.moveTo(p, kHold);  // 0x105
  d.ctrl(0x100);                                    // arm homing
  d.step();
  EXPECT_EQ(d.ch().indexStatus() & 0x300u, 0x100u);  // armed [8], not homed [9]
  d.setIndex(true);
  d.step(kHold);
  // idx_rise & home_armed: count <- preload, latch <- the count before (0x105), disarm, homed.
  EXPECT_EQ(d.count(), 0x100u);
  EXPECT_EQ(d.st().latch_count, 0x105u);
  EXPECT_EQ(d.ch().indexStatus() & 0x300u, 0x200u);
  d.setIndex(false);
  d.moveTo(6, kHold);  // 0x101
  d.setIndex(true);
  d.step(kHold);  // second index: latched, not preloaded
  EXPECT_EQ(d.count(), 0x101u);
  EXPECT_EQ(d.st().latch_count, 0x101u);
  EXPECT_EQ(d.st().idx_cnt, 2u);
  // Clear: idx_cnt, idx_valid, homed to 0; the latch stays.
  d.ctrl(0x1);
  d.step();
  EXPECT_EQ(d.ch().indexStatus() & 0x31Fu, 0x000u);
  EXPECT_EQ(d.st().latch_count, 0x101u);
  EXPECT_EQ(d.ch().indexLatch(), (1u << 25) | 0x101u);  // count field 0 after the clear
}

TEST(EncChannel, HomingPreloadAlsoClearsOverflow) {
  ChannelDriver d = armedDriver();
  d.load(0xFFFFFF);
  d.step();
  d.moveTo(1, kHold);  // wrap: ovf 1
  ASSERT_TRUE(d.st().ovf);
  d.ctrl(0x100);
  d.step();
  d.setIndex(true);
  d.step(kHold);
  EXPECT_EQ(d.ch().encData(), 0x00FFFFFFu);  // preload_q = 0xFFFFFF, ovf 0
  EXPECT_TRUE(d.st().latch_ovf);
}

TEST(EncChannel, IndexStatusWriteWinsOverSimultaneousIndexDisarmAndIncrement) {
  ChannelDriver d = armedDriver();
  d.ctrl(0x100);
  d.step();
  d.setIndex(true);
  d.step(kCountEdge);
  d.ctrl(0x101);  // arm again and clear, on the idx_rise edge
  d.step();
  // home_armed <= w[8] = 1 (wins over the disarm); clear wins over idx_cnt++ and homed <= 1;
  // the count is still preloaded (preload_q = reset 0x800000 = count) and the latch taken.
  EXPECT_TRUE(d.st().home_armed);
  EXPECT_FALSE(d.st().homed);
  EXPECT_EQ(d.st().idx_cnt, 0u);
  EXPECT_FALSE(d.st().idx_valid);
  EXPECT_EQ(d.st().latch_count, 0x800000u);
}

TEST(EncChannel, RunCountsNMinusOneForEventsNCyclesApart) {
  ChannelDriver d = armedDriver();
  d.moveTo(1, 50);  // event at edge N+3 of this move; then 50 - 13 = 37 edges
  // RUN counts from 0 at the event edge: after 50 - (N+3) - 1 = 37 more edges, RUN = 37.
  EXPECT_EQ(d.ch().run() & kMax26, 37u);
  d.moveTo(2, 50);                  // next event exactly 50 edges after the first
  EXPECT_EQ(d.st().q[0].val, 49u);  // dVRK: "49 for edges 50 cycles apart"
  d.moveTo(3, 16);  // event 3 at the 13th edge of this 16-edge hold (16 >= N passes the filter)
  d.moveTo(4, 50);  // event 4: (16 - 13) + 13 = 16 edges after event 3
  EXPECT_EQ(d.st().q[0].val, 15u);
  EXPECT_EQ(d.st().q[1].val, 49u);
}

TEST(EncChannel, RunSaturatesAtMax26AndSetsItsOverflow) {
  // No events from reset: run_q = number of edges since reset until it reaches Max26 (2^26 - 1
  // edges), then holds and run_ovf_q rises one edge later. 2^26 edges: about 0.3 s of model time.
  ChannelDriver d;
  d.step(static_cast<int>(kMax26) - 1);
  EXPECT_EQ(d.ch().run(), kMax26 - 1);
  d.step();
  EXPECT_EQ(d.ch().run(), kMax26);  // Max26 reached, overflow not yet
  d.step();
  EXPECT_EQ(d.ch().run(), 0x80000000u | kMax26);
  d.step(1000);
  EXPECT_EQ(d.ch().run(), 0x80000000u | kMax26);
  // The next event puts {Max26, ovf 1} into q1 and restarts RUN.
  d.setPosition(1);
  d.step(kCountEdge + 1);
  EXPECT_EQ(d.ch().qtr1(), 0x80000000u | 0x40000000u | (0x8u << 26) | kMax26);
  EXPECT_EQ(d.ch().run(), 0x40000000u);
  EXPECT_EQ(d.ch().period() >> 31, 1u);
}

TEST(EncChannel, ClosedFormRunIsExactAtTheSaturationBoundary) {
  // stepSettled(n) (EncBank's fast path) against n single settled edges: reaching Max26 exactly
  // leaves the overflow clear, the edge after it sets it.
  EncChannel fast{EncChannelParams{}};
  EncChannel slow{EncChannelParams{}};
  const EncChannelInputs idle{};
  for (int i = 0; i < 40; ++i) {
    fast.step(idle);
    slow.step(idle);
  }
  ASSERT_TRUE(fast.settled());
  const std::uint32_t room = kMax26 - (fast.run() & kMax26);
  fast.stepSettled(std::uint64_t{room} - 1);
  for (std::uint32_t i = 0; i + 1 < room; ++i) slow.stepSettled();
  EXPECT_EQ(fast.run(), kMax26 - 1);
  EXPECT_EQ(slow.run(), fast.run());
  EncChannel at = fast;
  at.stepSettled(1);  // exactly to Max26
  EXPECT_EQ(at.run(), kMax26);
  fast.stepSettled(2);  // one past it
  slow.stepSettled();
  slow.stepSettled();
  EXPECT_EQ(fast.run(), 0x80000000u | kMax26);
  EXPECT_EQ(slow.run(), fast.run());
}

// PERIOD is the sum q1..q4 while it fits in 26 bits (docs/rtl.md section 5): a sum of exactly
// 0x3FFFFFF fits, one more sets the overflow bit [31] and saturates. Random motion never lands on
// the boundary, so the four intervals are placed by hand (the same derivation as the RTL's
// EncChannel.PeriodAtExactlyMax26FitsAndOneMoreOverflows in tests/rtl/enc): a position held for
// n edges puts n - 1 into the next event's queue entry.
TEST(EncChannel, PeriodAtExactlyMax26FitsAndOneMoreOverflows) {
  constexpr std::uint32_t kQa = 99;  // the oldest of the four, replaced by the fifth
  constexpr std::uint32_t kQb = 0x1000000;
  constexpr std::uint32_t kQc = 0x1000000;
  constexpr std::uint32_t kQd = kMax26 - kQa - kQb - kQc;
  ChannelDriver d = armedDriver();
  std::int64_t p = 0;
  d.moveTo(++p, static_cast<int>(kQa + 1));  // event 0 (its entry, RUN since reset, is q5 later)
  std::uint32_t sum = 0;
  for (std::uint32_t q : {kQb, kQc, kQd}) {
    d.moveTo(++p, static_cast<int>(q + 1));
    sum += d.ch().qtr1() & kMax26;
  }
  d.moveTo(++p, 50);  // event 4: q1..q4 = kQd, kQc, kQb, kQa
  sum += d.ch().qtr1() & kMax26;
  ASSERT_EQ(sum, kMax26) << "the intervals did not land as placed";
  // ovf 0 | dir 1 | no reversal | no error | not partial | 0 | 0x3FFFFFF
  EXPECT_EQ(d.ch().period(), 0x40000000u | kMax26);
  // Event 5 comes kQa + 2 edges after event 4: q1..q4 = kQa + 1, kQd, kQc, kQb, one over.
  d.step(static_cast<int>(kQa + 2) - 50);
  d.moveTo(++p, 50);
  ASSERT_EQ(d.ch().qtr1() & kMax26, kQa + 1);
  EXPECT_EQ(d.ch().period(), 0x80000000u | 0x40000000u | kMax26);
}

// Forward edges D = 100 cycles apart, the first sampled at step 20 after reset (arming is done by
// then). Event i is at step 20 + 100 i + (N+3); the first entry holds run since reset: the event
// edge is step number 20 + 12 + 1 = 33 (steps counted from 1), run_q before it = 32.
class EncChannelSequence : public ::testing::Test {
 protected:
  static constexpr int kD = 100;
  void SetUp() override { d_.step(20); }
  // Move to position p and hold it kD edges; its event is the 13th of them (edge N+3).
  void edgeTo(int p) {
    d_.setPosition(p);
    d_.step(kD);
  }
  ChannelDriver d_;
};

TEST_F(EncChannelSequence, QtrAndPeriodFieldsAfterKnownForwardEdges) {
  // Masks forward: 0->1 A up (8), 1->2 B up (4), 2->3 A dn (2), 3->4 B dn (1), 4->5 A up (8).
  edgeTo(1);
  // q1 = {32, ovf 0, dir 1, err 0, mask 8}; q2..q5 reset entries.
  EXPECT_EQ(d_.ch().qtr1(), 0x40000000u | (0x8u << 26) | 32u);
  // PERIOD: sum = 32 + 3*Max26 > Max26 -> ovf, dir 1, dirs {1,0,0,0} differ -> [29], partial.
  EXPECT_EQ(d_.ch().period(), 0x80000000u | 0x40000000u | 0x20000000u | 0x08000000u | kMax26);
  edgeTo(2);
  edgeTo(3);
  edgeTo(4);
  // Four events: q1..q4 = 99 (mask 1), 99, 99, 32; q5 still reset (dir 0). sum = 329.
  EXPECT_EQ(d_.ch().qtr1(), 0x40000000u | (0x1u << 26) | 99u);
  // partial until 5; dir change, since q5's reset direction 0 differs from q1..q4's 1
  EXPECT_EQ(d_.ch().period(), 0x40000000u | 0x20000000u | 0x08000000u | 329u);
  EXPECT_EQ(d_.ch().qtr5(), 0x83FFFFFFu);
  // RUN: the event is the 13th of the 100 edges of the move, so RUN = 100 - 13 = 87.
  EXPECT_EQ(d_.ch().run(), 0x40000000u | 87u);
  edgeTo(5);
  // Five events: partial clears; q5 = first event {32, dir 1, mask 8}; sum = 4 * 99 = 396.
  EXPECT_EQ(d_.ch().period(), 0x40000000u | 396u);
  EXPECT_EQ(d_.ch().qtr1(), 0x40000000u | (0x8u << 26) | 99u);
  EXPECT_EQ(d_.ch().qtr5(), 0x40000000u | (0x8u << 26) | 32u);
  edgeTo(6);
  EXPECT_EQ(d_.ch().qtr5(), 0x40000000u | (0x4u << 26) | 99u);  // same edge type as QTR1
  EXPECT_EQ(d_.ch().qtr1(), 0x40000000u | (0x4u << 26) | 99u);
}

// The direction-change bit looks at q1..q5: q5 is the edge the cycle starts on. After a reversal
// at position 6 the reversed edges 5, 4, 3, 2 all see the forward edge of 6 in q1..q5; edge 2's
// "cycle" runs from boundary 5|6 (crossed forward, then back) to 2|3: three counts, not four.
TEST_F(EncChannelSequence, DirChangeBitIsSetForFourEventsAfterAReversal) {
  for (int p = 1; p <= 6; ++p) edgeTo(p);
  ASSERT_EQ(d_.ch().period() >> 29, 0x2u);  // dir 1, no dir change
  // Reversal 6 -> 5 (state 2 -> 1: B falls, mask b_dn = 1, dir 0): q1 dir 0, q2..q4 dir 1.
  edgeTo(5);
  EXPECT_EQ(d_.ch().period(), 0x20000000u | 396u);
  EXPECT_EQ(d_.ch().qtr1(), (0x1u << 26) | 99u);
  edgeTo(4);
  EXPECT_EQ(d_.ch().period() >> 28, 0x2u);
  edgeTo(3);
  EXPECT_EQ(d_.ch().period() >> 28, 0x2u);
  edgeTo(2);  // the fourth reversed edge: q1..q4 dir 0, q5 (edge 6) dir 1
  EXPECT_EQ(d_.ch().period(), 0x20000000u | 396u);
  edgeTo(1);  // q1..q5 all dir 0: a clean four-count cycle from boundary 5|6 to 1|2
  EXPECT_EQ(d_.ch().period(), 396u);
}

TEST_F(EncChannelSequence, ErrorBitCoversFourEventsAfterAnIllegalOne) {
  for (int p = 1; p <= 5; ++p) edgeTo(p);  // state 1 (A=1,B=0)
  // Illegal: state 1 -> state 3 (A falls, B rises together). ev_dir = dir_q = 1,
  // mask = {a_up 0, b_up 1, a_dn 1, b_dn 0} = 6, err 1.
  d_.setLines(false, true);
  d_.step(kD);
  EXPECT_EQ(d_.ch().qtr1(), 0x40000000u | (0x6u << 26) | 99u);
  EXPECT_EQ(d_.ch().period(), 0x50000000u | 396u);  // dir 1, err [28]
  // Continue forward from state 3 (position 7): 8 (B falls), 9, 10, 11.
  edgeTo(8);
  EXPECT_EQ(d_.ch().period() >> 28, 0x5u);
  edgeTo(9);
  EXPECT_EQ(d_.ch().period() >> 28, 0x5u);
  edgeTo(10);
  EXPECT_EQ(d_.ch().period() >> 28, 0x5u);  // the illegal entry is q4
  edgeTo(11);
  EXPECT_EQ(d_.ch().period(), 0x40000000u | 396u);  // now in q5: flag gone
  EXPECT_EQ(d_.count(), kMid + 5 + 4);              // the illegal event did not count
}

TEST(EncChannel, FastPathMatchesTheFullUpdateOnRandomStimulus) {
  // Random lines (holds from 1 cycle, i.e. glitches, to a few hundred), random preloads, index
  // status writes and resets; a second channel with the fast path off must agree on every
  // register after every edge. Short debounce lengths too, so more events happen.
  for (const EncChannelParams params : {EncChannelParams{}, EncChannelParams{2, 5}}) {
    EncChannel fast(params);
    EncChannel full(params);
    full.setFastPath(false);
    std::mt19937 rng(1234);
    std::uniform_int_distribution<int> hold(1, 300);
    std::uniform_int_distribution<int> pct(0, 9999);
    EncChannelInputs in;
    int next_a = 0, next_b = 0, next_i = 0;
    for (int cycle = 0; cycle < 1000000; ++cycle) {
      if (cycle >= next_a) {
        in.a = !in.a;
        next_a = cycle + hold(rng);
      }
      if (cycle >= next_b) {
        in.b = !in.b;
        next_b = cycle + hold(rng);
      }
      if (cycle >= next_i) {
        in.index = !in.index;
        next_i = cycle + 4 * hold(rng);
      }
      in.load = pct(rng) < 5;
      in.load_value = static_cast<std::uint32_t>(rng());
      in.ctrl_we = pct(rng) < 5;
      in.ctrl_wdata = static_cast<std::uint32_t>(rng()) & 0x101u;
      in.rst = pct(rng) == 0;
      fast.step(in);
      full.step(in);
      ASSERT_TRUE(test::sameState(fast.state(), full.state())) << "cycle " << cycle;
    }
    EXPECT_GT(fast.state().ev_cnt, 0u);
  }
}

}  // namespace
}  // namespace petmoco::model
