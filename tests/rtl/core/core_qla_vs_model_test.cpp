// SPDX-License-Identifier: MIT
// The QLA build of the board core (board_core NumEnc = 4, HwVersion "QLA1", the Verilated
// petmoco_rtl_board_core_qla) against the reference model built for the QLA
// (model::BoardCore with InterfaceBoard::kQla): the identification the stock host reads, the
// 28-quadlet Rev 7 block, DIGIN with the home/limit switches, the 5-quadlet real-time write and
// its control quadlet, the broadcast read, the PROM interface, and a randomized run of frames and
// moving lines (quadrature steps, reversals, illegal transitions, glitches, switch changes) with
// junk frames.
#include <gtest/gtest.h>

#include <cstdint>
#include <cstdlib>
#include <random>
#include <utility>
#include <vector>

#include "../enc/rtl_test_env.hpp"
#include "core_frames.hpp"
#include "core_harness.hpp"
#include "core_prom_cases.hpp"
#include "petmoco/proto/rt_block.hpp"

namespace petmoco::test {
namespace {

constexpr int kBoard = 3;
using Mask = std::vector<std::pair<std::size_t, std::size_t>>;

/// Big-endian quadlet k of a block reply's data (UDP reply: payload at 42, data at 42 + 20).
std::uint32_t replyQuadlet(const std::vector<std::uint8_t>& r, std::size_t k) {
  const std::size_t at = 42 + 20 + 4 * k;
  return static_cast<std::uint32_t>(r.at(at)) << 24 |
         static_cast<std::uint32_t>(r.at(at + 1)) << 16 |
         static_cast<std::uint32_t>(r.at(at + 2)) << 8 | r.at(at + 3);
}

class QlaCoreVsModel : public ::testing::Test {
 protected:
  QlaCoreHarness h{77, kBoard};
  Fw fw{kBoard, 0, 0, proto::kFwCtrlNoForward};

  std::uint8_t nextTl() { return fw.tl = static_cast<std::uint8_t>((fw.tl + 1) & 0x3F); }

  /// Run until the RTL is idle, changing nothing; compare the replies (RUN bytes masked).
  bool settle(const char* what, const Mask& mask = {}) {
    for (std::uint64_t n = 0; n < 400000; ++n) {
      h.tick();
      if (n >= 2 && h.rtl().idle()) break;
    }
    return h.compareReplies(what, mask);
  }

  /// The model's reply to a quadlet read of `addr` (after the RTL's was compared to it).
  std::uint32_t readModel(std::uint16_t addr) {
    model::CoreContext ctx;
    ctx.enc = &h.enc();
    return h.core().readRegister(addr, ctx);
  }

  void readAndCompare(std::uint16_t addr, const char* what) {
    nextTl();
    h.send(viaUdp(kBoard, quadReadReq(fw, addr)));
    Mask m;
    if (freeRunning(addr)) m.push_back({42 + 12, 42 + 16});
    ASSERT_TRUE(settle(what, m)) << std::hex << addr;
  }

  void compareAllRegisters(const char* what) {
    forEveryRegisterAddress([&](std::uint16_t a) { readAndCompare(a, what); });
  }

  /// A real-time block read of `nq` quadlets; returns the RTL's reply (after the comparison).
  std::vector<std::uint8_t> realTimeRead(std::size_t nq, const char* what) {
    nextTl();
    h.send(viaUdp(kBoard, blockReadReq(fw, 0, 4 * nq)));
    for (std::uint64_t n = 0; n < 400000; ++n) {
      h.tick();
      if (n >= 2 && h.rtl().idle()) break;
    }
    std::vector<std::uint8_t> got;
    if (!h.rtl().replies().empty()) got = h.rtl().replies().back().bytes;
    EXPECT_TRUE(h.compareReplies(what)) << nq;
    return got;
  }
};

TEST_F(QlaCoreVsModel, IdentifiesAsQla1WithFourChannels) {
  compareAllRegisters("QLA register dump after reset");
  EXPECT_EQ(readModel(4), 0x514C4131u);  // "QLA1", which the RTL matched above
  EXPECT_EQ(readModel(0) >> 28, 4u);
  EXPECT_EQ((readModel(0) >> 24) & 0xFu, static_cast<std::uint32_t>(kBoard));
  EXPECT_EQ(readModel(7), 7u);
  EXPECT_EQ(readModel(0x50 | 5), 0u);  // no channel 5
}

TEST_F(QlaCoreVsModel, RealTimeBlockIsTheRev7QlaLayoutWithTheSwitchesInDigin) {
  // Channel 2's A and channel 4's index high, home 1, positive limit 3, negative limit 4.
  h.setLines(0x02, 0x00, 0x08, 0x0841);
  for (int k = 0; k < 100; ++k) h.tick();
  const auto r = realTimeRead(28, "28-quadlet block");
  ASSERT_EQ(r.size(), 42u + 20u + 4u * 28u + 4u + 8u);
  // DIGIN: [27:24] A, [23:20] B, [19:16] I, [11:0] the switches.
  EXPECT_EQ(replyQuadlet(r, 2), 0x02080841u);
  EXPECT_EQ(replyQuadlet(r, 1) >> 28, 4u);
  for (std::size_t k = 4; k < 8; ++k) EXPECT_EQ(replyQuadlet(r, k), 0u) << k;  // ADC
  for (std::size_t k = 8; k < 12; ++k) EXPECT_EQ(replyQuadlet(r, k) & 0xFFFFFFu, 0x800000u) << k;
  for (std::size_t nq : {1u, 4u, 27u, 29u, 32u, 33u, 52u, 60u, 100u}) realTimeRead(nq, "block");
  // Channel 1 one step forward (A rises), read while the filters are still settling and after.
  h.setLines(0x03, 0x00, 0x08, 0x0841);
  for (int k = 0; k < 12; ++k) realTimeRead(28, "block while channel 1 moves");
  const auto moved = realTimeRead(28, "block after channel 1 moved");
  ASSERT_FALSE(moved.empty());
  EXPECT_EQ(replyQuadlet(moved, 8), 0x800001u);
}

TEST_F(QlaCoreVsModel, FiveQuadletRealTimeWritesAgree) {
  auto status = [&] { return readModel(0); };
  // Unicast: 4 DAC quadlets (none valid) and the control quadlet: power on.
  nextTl();
  h.send(viaUdp(kBoard, blockWriteReq(fw, 0, {0, 0, 0, 0, 0x000C0000})));
  ASSERT_TRUE(settle("real-time write, power on"));
  readAndCompare(0, "STATUS after the real-time write");
  EXPECT_EQ(status() & 0x000C0000u, 0x000C0000u);
  // Amplifiers 1 and 3 on, relay on, with valid DAC quadlets.
  const std::uint32_t dac = proto::makeDacQuadlet(true, false, kBoard, 0x8000);
  nextTl();
  h.send(viaUdp(kBoard, blockWriteReq(fw, 0, {dac, dac, dac, dac, 0x00030505})));
  ASSERT_TRUE(settle("real-time write, amplifiers 1 and 3, relay"));
  readAndCompare(0, "STATUS after the amplifier write");
  EXPECT_EQ(status() & 0x0003000Fu, 0x00030005u);
  // Valid DAC quadlets and control 0: no STATUS write.
  nextTl();
  h.send(viaUdp(kBoard, blockWriteReq(fw, 0, {dac, 0, 0, 0, 0})));
  ASSERT_TRUE(settle("real-time write, control 0"));
  EXPECT_EQ(status() & 0x0003000Fu, 0x00030005u);
  // Broadcast: groups of 5, ours (board id in the first DAC quadlet) second: amplifiers off.
  Fw b = fw;
  b.node = 0x3F;
  std::vector<std::uint32_t> bc(10, 0);
  bc[0] = proto::makeDacQuadlet(true, false, 1, 0);
  bc[4] = 0x000C0000 | 0x00000F00;  // not ours
  bc[5] = proto::makeDacQuadlet(true, false, kBoard, 0);
  bc[9] = 0x00000F00;
  nextTl();
  h.send(viaUdp(kBoard, blockWriteReq(b, 0, bc)));
  ASSERT_TRUE(settle("broadcast real-time write"));
  EXPECT_EQ(status() & 0x0000000Fu, 0u);
  // Too short (4 quadlets): nothing; a 9-quadlet (8-channel) layout: its first 5 are taken.
  nextTl();
  h.send(viaUdp(kBoard, blockWriteReq(fw, 0, {0, 0, 0, 0x00080000})));
  ASSERT_TRUE(settle("4-quadlet real-time write"));
  EXPECT_NE(status() & 0x00040000u, 0u);
  nextTl();
  h.send(viaUdp(kBoard, blockWriteReq(fw, 0, {0, 0, 0, 0, 0x00080000, 0, 0, 0, 0})));
  ASSERT_TRUE(settle("9-quadlet real-time write"));
  EXPECT_EQ(status() & 0x00040000u, 0u);
  compareAllRegisters("register dump after the real-time writes");
}

TEST_F(QlaCoreVsModel, BroadcastQueryAndHubReadsAgree) {
  h.setLines(0x05, 0x0A, 0x01, 0x0123);
  Fw bc = fw;
  bc.node = 0x3F;
  const std::uint32_t ours = 1u << kBoard;
  std::uint32_t seq = 1;
  for (std::uint32_t mask : {ours, ours | 0x3u, 0x1u, ours | 0xF000u}) {
    nextTl();
    h.send(viaUdp(kBoard, quadWriteReq(bc, 0x1800, seq++ << 16 | mask)));
    ASSERT_TRUE(settle("broadcast query"));
    int n = 0;
    for (int b = 0; b < 16; ++b) n += static_cast<int>((mask >> b) & 1u);
    nextTl();
    h.send(viaUdp(kBoard, blockReadReq(fw, 0x1000, 4 * static_cast<std::size_t>(29 * n + 1))));
    ASSERT_TRUE(settle("hub block read")) << std::hex << mask;
    readAndCompare(0x1800, "query register");
  }
}

// The PROM interface of the QLA build against the model's (core_prom_cases.hpp).
TEST_F(QlaCoreVsModel, PromCommandsAndBlockWritesAgree) {
  promCommandsAndBlockWritesAgree(h, fw, kBoard);
}

std::uint64_t randomizedFrames() { return test::envCount("PETMOCO_QLA_FRAMES", 3000); }

// Random frames of every kind the stock host sends to a QLA board, and junk, with the lines and
// switches moving between them (and, under real-time reads and broadcast queries, whose samples
// are exact at the decision cycle, while the frame is in flight).
TEST_F(QlaCoreVsModel, RandomizedFramesAndLinesAgree) {
  nextTl();
  h.send(viaUdp(kBoard, quadWriteReq(fw, 3, 0)));  // watchdog off: its bit moves by itself
  ASSERT_TRUE(settle("TIMEOUT = 0"));
  std::mt19937_64 rng(0x51A1);
  auto pick = [&](int n) { return static_cast<int>(rng() % static_cast<unsigned>(n)); };
  std::uint32_t pos[4] = {0, 0, 0, 0};  // quadrature phase per channel
  std::uint32_t a = 0, b = 0, idx = 0;
  std::uint16_t sw = 0;
  auto applyLines = [&] { h.setLines(a, b, idx, sw); };
  auto step = [&](int ch, bool forward) {
    pos[ch] = (pos[ch] + (forward ? 1u : 3u)) & 3u;
    static constexpr std::uint32_t kA[4] = {0, 1, 1, 0}, kB[4] = {0, 0, 1, 1};
    const std::uint32_t bit = 1u << ch;
    a = (a & ~bit) | (kA[pos[ch]] ? bit : 0u);
    b = (b & ~bit) | (kB[pos[ch]] ? bit : 0u);
  };
  // Lines moving while a frame is in flight (real-time reads and queries only).
  auto settleMoving = [&](const char* what) {
    for (std::uint64_t n = 0; n < 400000; ++n) {
      if (pick(40) == 0) {
        step(pick(4), pick(3) != 0);
        if (pick(8) == 0) idx ^= 1u << pick(4);
        if (pick(8) == 0) sw = static_cast<std::uint16_t>(sw ^ (1u << pick(12)));
        applyLines();
      }
      h.tick();
      if (n >= 2 && h.rtl().idle()) break;
    }
    return h.compareReplies(what);
  };
  static constexpr std::uint16_t kReads[] = {0,    1,    2,    3,      4,      7,      10,    11,
                                             12,   15,   0x14, 0x15,   0x16,   0x17,   0x19,  0x1A,
                                             0x1B, 0x1C, 0x25, 0x36,   0x47,   0x45,   0x54,  0x55,
                                             0x85, 0x08, 0x09, 0x2000, 0x1800, 0x4100, 0x4102};
  const std::uint64_t n = randomizedFrames();
  std::uint64_t seq = 1;
  for (std::uint64_t i = 0; i < n; ++i) {
    // The lines between frames: steps, a reversal, an illegal jump, a glitch, switch changes.
    switch (pick(6)) {
      case 0:
        for (int k = 1 + pick(6); k > 0; --k) step(pick(4), true);
        break;
      case 1:
        step(pick(4), false);
        break;
      case 2:  // both lines of a channel at once (illegal transition)
        pos[pick(4)] ^= 2u;
        for (int ch = 0; ch < 4; ++ch) {
          static constexpr std::uint32_t kA[4] = {0, 1, 1, 0}, kB[4] = {0, 0, 1, 1};
          a = (a & ~(1u << ch)) | (kA[pos[ch]] << ch);
          b = (b & ~(1u << ch)) | (kB[pos[ch]] << ch);
        }
        break;
      case 3: {  // a glitch of 1..12 cycles on a line, then back
        const std::uint32_t save_a = a, save_idx = idx;
        a ^= 1u << pick(4);
        idx ^= 1u << pick(4);
        applyLines();
        for (int k = 1 + pick(12); k > 0; --k) h.tick();
        a = save_a;
        idx = save_idx;
        break;
      }
      case 4:
        sw = static_cast<std::uint16_t>(rng() & model::kSwitchMask);
        idx ^= 1u << pick(4);
        break;
      default:
        break;
    }
    // Lines 5..8 of the connector are not the QLA's: random levels that must change nothing.
    a = (a & 0xFu) | static_cast<std::uint32_t>(rng() & 0xF0u);
    applyLines();
    for (int k = pick(120); k > 0; --k) h.tick();
    nextTl();
    switch (pick(8)) {
      case 0:
      case 1:  // real-time read, lines moving
        h.send(
            viaUdp(kBoard,
                   blockReadReq(fw, 0, 4 * static_cast<std::size_t>(pick(3) ? 28 : 1 + pick(40)))));
        ASSERT_TRUE(settleMoving("real-time read")) << i;
        break;
      case 2: {  // quadlet or block read of a register, lines held
        const std::uint16_t addr = kReads[pick(sizeof kReads / sizeof kReads[0])];
        const bool block = pick(3) == 0;
        const std::size_t nq = block ? static_cast<std::size_t>(1 + pick(20)) : 1;
        h.send(viaUdp(kBoard, block ? blockReadReq(fw, addr, 4 * nq) : quadReadReq(fw, addr)));
        Mask m;
        for (std::size_t q = 0; q < nq; ++q) {
          if (freeRunning(static_cast<std::uint16_t>(addr + q))) {
            const std::size_t at = 42 + (block ? 20 : 12) + 4 * q;
            m.push_back({at, at + 4});
          }
        }
        ASSERT_TRUE(settle("register read", m)) << i << " " << std::hex << addr;
        break;
      }
      case 3: {  // STATUS, preload or PHYCTRL writes
        const std::uint32_t v = static_cast<std::uint32_t>(rng());
        const std::uint16_t addr = pick(2)   ? 0
                                   : pick(2) ? static_cast<std::uint16_t>(0x14 + 16 * pick(5))
                                             : 1;
        h.send(viaUdp(kBoard, quadWriteReq(fw, addr, addr == 0 ? (v & 0x000F0F0Fu) : v)));
        ASSERT_TRUE(settle("quadlet write")) << i;
        break;
      }
      case 4: {  // real-time write: 5 quadlets (the QLA layout), a broadcast of groups, or 9
        std::vector<std::uint32_t> q(pick(4) == 0 ? 9 : 5);
        for (std::size_t k = 0; k + 1 < q.size(); ++k) {
          q[k] =
              proto::makeDacQuadlet(pick(2) != 0, false, kBoard, static_cast<std::uint16_t>(rng()));
          if (q.size() == 9) q[k] = static_cast<std::uint32_t>(pick(2)) << 29 | pick(2) << 28;
        }
        q.back() = static_cast<std::uint32_t>(rng()) & 0x000F0F0Fu;
        Fw w = fw;
        if (pick(3) == 0) {  // broadcast: another board's group first
          w.node = 0x3F;
          std::vector<std::uint32_t> other = {proto::makeDacQuadlet(true, false, 9, 0), 0, 0, 0,
                                              0x000C0F0Fu};
          q.insert(q.begin(), other.begin(), other.end());
        }
        h.send(viaUdp(kBoard, blockWriteReq(w, 0, q)));
        ASSERT_TRUE(settle("real-time write")) << i;
        break;
      }
      case 5: {  // broadcast query (lines moving) and the hub read
        Fw bq = fw;
        bq.node = 0x3F;
        const std::uint32_t mask = static_cast<std::uint32_t>(rng()) & 0xFFFFu;
        h.send(viaUdp(kBoard,
                      quadWriteReq(bq, 0x1800, static_cast<std::uint32_t>(seq++ << 16) | mask)));
        ASSERT_TRUE(settleMoving("broadcast query")) << i;
        nextTl();
        h.send(
            viaUdp(kBoard, blockReadReq(fw, 0x1000, 4 * static_cast<std::size_t>(1 + pick(120)))));
        ASSERT_TRUE(settle("hub read")) << i;
        break;
      }
      default: {  // a fuzzed frame, then a probe
        bool bad = false;
        h.send(fuzzFrame(rng, kBoard, fw, bad), bad);
        nextTl();
        h.send(viaUdp(kBoard, quadReadReq(fw, kReads[pick(10)])));
        ASSERT_TRUE(settle("fuzz frame and probe")) << i;
        break;
      }
    }
  }
  compareAllRegisters("register dump after the randomized run");
}

}  // namespace
}  // namespace petmoco::test
