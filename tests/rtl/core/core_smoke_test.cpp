// SPDX-License-Identifier: MIT
// The board core RTL answering packets, with expected values written by hand from docs/board.md
// and docs/protocol.md (the frame-level model comparison is in core_vs_model_test.cpp).
#include <gtest/gtest.h>

#include <cstdint>
#include <vector>

#include "core_frames.hpp"
#include "petmoco/proto/packet.hpp"
#include "petmoco/rtl/board_core_sim.hpp"
#include "petmoco/simnet/eth_frame.hpp"

namespace petmoco::test {
namespace {

using simnet::get16;
using simnet::get32;

constexpr int kBoardId = 3;
const Fw kFw{kBoardId, 0, 0, proto::kFwCtrlNoForward};

Fw withTl(std::uint8_t tl) {
  Fw fw = kFw;
  fw.tl = tl;
  return fw;
}
std::vector<std::uint8_t> quadRead(std::uint16_t addr, std::uint8_t tl) {
  return quadReadReq(withTl(tl), addr);
}
std::vector<std::uint8_t> quadWrite(std::uint16_t addr, std::uint32_t v, std::uint8_t tl) {
  return quadWriteReq(withTl(tl), addr, v);
}
std::vector<std::uint8_t> blockRead(std::uint16_t addr, std::size_t nbytes, std::uint8_t tl) {
  return blockReadReq(withTl(tl), addr, nbytes);
}
std::vector<std::uint8_t> udpTo(const std::vector<std::uint8_t>& payload,
                                std::uint16_t dport = 1394) {
  return simnet::udpFrame(simnet::boardMac(kBoardId), kHostMac, kHostIp, kBoardIp, 40000, dport,
                          payload);
}

class CoreTest : public ::testing::Test {
 protected:
  rtl::BoardCoreSim core{42, kBoardId};

  /// Sends a frame, runs until idle, and returns the replies it produced.
  std::vector<std::vector<std::uint8_t>> exchange(const std::vector<std::uint8_t>& frame) {
    core.send(frame);
    EXPECT_TRUE(core.runUntilIdle());
    std::vector<std::vector<std::uint8_t>> out;
    while (!core.replies().empty()) {
      out.push_back(core.replies().front().bytes);
      core.replies().pop_front();
    }
    return out;
  }

  std::uint32_t readQuad(std::uint16_t addr) {
    auto r = exchange(simnet::padded(udpTo(quadRead(addr, 5))));
    EXPECT_EQ(r.size(), 1u);
    if (r.size() != 1) return 0xDEADBEEF;
    auto p = simnet::udpPayload(r[0]);
    EXPECT_EQ(p.size(), 28u);
    return p.size() == 28 ? get32(&p[12]) : 0xDEADBEEF;
  }
};

TEST_F(CoreTest, AnswersArpWhileUnassignedAndAdoptsTheAddress) {
  auto r = exchange(simnet::padded(simnet::arpRequest(kHostMac, kHostIp, kBoardIp)));
  ASSERT_EQ(r.size(), 1u);
  const auto& f = r[0];
  ASSERT_EQ(f.size(), 42u);
  EXPECT_EQ(get16(&f[12]), 0x0806u);
  EXPECT_EQ(get16(&f[20]), 2u);  // reply
  for (int i = 0; i < 6; ++i) {
    EXPECT_EQ(f[static_cast<std::size_t>(i)], kHostMac[static_cast<std::size_t>(i)]);
    EXPECT_EQ(f[static_cast<std::size_t>(22 + i)],
              simnet::boardMac(kBoardId)[static_cast<std::size_t>(i)]);
    EXPECT_EQ(f[static_cast<std::size_t>(32 + i)], kHostMac[static_cast<std::size_t>(i)]);
  }
  EXPECT_EQ(get32(&f[28]), kBoardIp);
  EXPECT_EQ(get32(&f[38]), kHostIp);
  // IPADDR now holds 169.254.0.100 with the first octet in [7:0].
  EXPECT_EQ(readQuad(11), 0x6400FEA9u);
}

TEST_F(CoreTest, AnswersPingWithValidChecksums) {
  std::vector<std::uint8_t> data(56);
  for (std::size_t i = 0; i < data.size(); ++i) data[i] = static_cast<std::uint8_t>(i * 7);
  auto r = exchange(
      simnet::pingFrame(simnet::boardMac(kBoardId), kHostMac, kHostIp, kBoardIp, 0x1234, 9, data));
  ASSERT_EQ(r.size(), 1u);
  const auto& f = r[0];
  ASSERT_EQ(f.size(), 14u + 20 + 8 + 56);
  EXPECT_EQ(simnet::onesComplementSum(&f[14], 20), 0xFFFFu);      // IPv4 header checksum verifies
  EXPECT_EQ(simnet::onesComplementSum(&f[34], 8 + 56), 0xFFFFu);  // ICMP checksum verifies
  EXPECT_EQ(f[34], 0u);                                           // echo reply
  EXPECT_EQ(get16(&f[38]), 0x1234u);
  EXPECT_EQ(get16(&f[40]), 9u);
  for (std::size_t i = 0; i < data.size(); ++i) EXPECT_EQ(f[42 + i], data[i]);
  EXPECT_EQ(get32(&f[26]), kBoardIp);  // the first unicast assigned our address
  EXPECT_EQ(get32(&f[30]), kHostIp);
}

TEST_F(CoreTest, QuadletReadsOfIdentificationRegisters) {
  EXPECT_EQ(readQuad(4), 0x44514C41u);     // "DQLA"
  EXPECT_EQ(readQuad(7), 7u);              // firmware version
  EXPECT_EQ(readQuad(2), 0x105u);          // PHY register 1 (gap count 5) at reset
  EXPECT_EQ(readQuad(0) >> 24, 0x83u);     // 8 channels, board 3
  EXPECT_EQ(readQuad(3), 0x1680u);         // watchdog period 30 ms
  EXPECT_EQ(readQuad(0x15), 0x00800000u);  // ch1 ENC_DATA after reset
  EXPECT_EQ(readQuad(12) >> 31, 1u);       // ETHRES: FPGA V2
}

TEST_F(CoreTest, QuadletReplyHasTheRev7HeaderAndExtraData) {
  auto r = exchange(simnet::padded(udpTo(quadRead(4, 0x2A))));
  ASSERT_EQ(r.size(), 1u);
  const auto& f = r[0];
  EXPECT_EQ(get16(&f[34]), 1394u);   // from port 1394
  EXPECT_EQ(get16(&f[36]), 40000u);  // to the requester's port
  EXPECT_EQ(simnet::onesComplementSum(&f[14], 20), 0xFFFFu);
  auto p = simnet::udpPayload(f);
  ASSERT_EQ(p.size(), 28u);
  EXPECT_EQ(get32(&p[0]), (0xFFD0u << 16) | (0x2Au << 10) | (6u << 4));
  EXPECT_EQ(get32(&p[4]), (0xFFC0u | kBoardId) << 16);
  EXPECT_EQ(get32(&p[8]), 0u);
  EXPECT_EQ(get32(&p[12]), 0x44514C41u);
  EXPECT_EQ(get32(&p[16]), 0u);
  proto::Reply reply;
  EXPECT_EQ(proto::decodeReply(p.data(), p.size(), reply), proto::CodecError::kOk);
}

TEST_F(CoreTest, RealTimeBlockReadHasSixtyQuadlets) {
  auto r = exchange(udpTo(blockRead(0, 240, 7)));
  ASSERT_EQ(r.size(), 1u);
  auto p = simnet::udpPayload(r[0]);
  ASSERT_EQ(p.size(), 240u + 32);
  EXPECT_EQ(get32(&p[0]) & 0xF0u, 0x70u);  // block response
  EXPECT_EQ(get32(&p[12]) >> 16, 240u);
  const std::uint8_t* q = &p[20];
  EXPECT_EQ(get32(q + 4) >> 24, 0x83u);  // STATUS
  for (int k = 0; k < 8; ++k) {
    EXPECT_EQ(get32(q + 4 * (12 + k)), 0x00800000u) << k;  // ENC_DATA
    EXPECT_EQ(get32(q + 4 * (36 + k)), 0x83FFFFFFu) << k;  // QTR5 at reset
    EXPECT_EQ(get32(q + 4 * (52 + k)), 0u) << k;           // INDEX_LATCH
  }
}

TEST_F(CoreTest, WritesAreSilentAndTakeEffect) {
  EXPECT_TRUE(
      exchange(simnet::padded(udpTo(quadWrite(0x14, 0x123456, 1)))).empty());  // ch1 preload
  EXPECT_EQ(readQuad(0x15), 0x00123456u);
  EXPECT_TRUE(exchange(simnet::padded(udpTo(quadWrite(0, 0x000C0000, 2)))).empty());  // power on
  EXPECT_EQ((readQuad(0) >> 18) & 1u, 1u);
}

TEST_F(CoreTest, DropsAndCountsFramesToAnotherPort) {
  EXPECT_TRUE(exchange(simnet::padded(udpTo(quadRead(4, 1), 1395))).empty());
  EXPECT_EQ(readQuad(0x4100 + 14), 1u);   // kDropUdpPort
  EXPECT_EQ(readQuad(12) & 0xFFFFu, 1u);  // ETHRES: one dropped frame
}

TEST_F(CoreTest, AnswersTheLongestBlockReadOf1440Bytes) {
  // The limit is inclusive (docs/board.md): 1440 bytes are answered, 1444 are refused (below).
  auto r = exchange(udpTo(blockRead(0x10, 1440, 3)));
  ASSERT_EQ(r.size(), 1u);
  auto p = simnet::udpPayload(r[0]);
  ASSERT_EQ(p.size(), 1440u + 32);
  EXPECT_EQ(get32(&p[12]) >> 16, 1440u);
}

TEST_F(CoreTest, RefusesTooLongBlockReadWithExtraDataOnly) {
  auto r = exchange(udpTo(blockRead(0x10, 1444, 3)));
  ASSERT_EQ(r.size(), 1u);
  auto p = simnet::udpPayload(r[0]);
  ASSERT_EQ(p.size(), 8u);
  EXPECT_EQ(p[0], 0x02u);  // packet dropped
}

// Watchdog (docs/board.md section 7): TIMEOUT in 256-cycle ticks; writes refresh it; on timeout
// STATUS[23] latches and the amplifiers go off until a power-up command.
TEST_F(CoreTest, WatchdogTimesOutAfterItsPeriodAndOnlyPowerUpClearsIt) {
  constexpr std::uint32_t kTicks = 8;  // 2048 cycles
  auto idleUntil = [&](std::uint64_t cycle) {
    while (core.cycle() < cycle) core.tick();
  };
  auto lastDecision = [&] { return core.taken().back().last_beat + 1; };
  EXPECT_TRUE(exchange(simnet::padded(udpTo(quadWrite(0, 0x000C0000, 1)))).empty());  // power on
  EXPECT_TRUE(exchange(simnet::padded(udpTo(quadWrite(0, 0x00000303, 2)))).empty());  // amps 0, 1
  EXPECT_TRUE(exchange(simnet::padded(udpTo(quadWrite(3, kTicks, 3)))).empty());
  const std::uint64_t refreshed = lastDecision();
  EXPECT_EQ(readQuad(0) & 0x0080000Fu, 0x3u);  // no timeout yet, amps 0 and 1 on
  // Reads do not refresh: 400 cycles before the period ends, still no timeout...
  idleUntil(refreshed + kTicks * 256 - 400);
  EXPECT_EQ((readQuad(0) >> 23) & 1u, 0u);
  // ... and 100 cycles after it, timed out with the amplifiers off.
  idleUntil(refreshed + kTicks * 256 + 100);
  std::uint32_t status = readQuad(0);
  EXPECT_EQ((status >> 23) & 1u, 1u);
  EXPECT_EQ(status & 0xFu, 0u);
  EXPECT_EQ((status >> 18) & 1u, 1u);  // board power is not changed by the watchdog
  // An ordinary write refreshes the counter but does not clear the latched flag.
  EXPECT_TRUE(exchange(simnet::padded(udpTo(quadWrite(1, 0, 4)))).empty());
  EXPECT_EQ((readQuad(0) >> 23) & 1u, 1u);
  // A power-up command (STATUS [19:18] = 11) clears it; writes within the period keep it clear.
  EXPECT_TRUE(exchange(simnet::padded(udpTo(quadWrite(0, 0x000C0000, 5)))).empty());
  EXPECT_EQ((readQuad(0) >> 23) & 1u, 0u);
  for (int k = 0; k < 5; ++k) {
    idleUntil(lastDecision() + kTicks * 256 - 600);
    EXPECT_TRUE(
        exchange(simnet::padded(udpTo(quadWrite(1, 0, static_cast<std::uint8_t>(6 + k))))).empty());
  }
  EXPECT_EQ((readQuad(0) >> 23) & 1u, 0u);
  // TIMEOUT = 0 disables it.
  EXPECT_TRUE(exchange(simnet::padded(udpTo(quadWrite(3, 0, 12)))).empty());
  idleUntil(core.cycle() + 20000);
  EXPECT_EQ((readQuad(0) >> 23) & 1u, 0u);
}

// The exact cycle of expiry (docs/board.md section 8): at cycle d the watchdog has counted d - r
// cycles, r being the end of reset or the decision cycle (last beat + 1) of the last write; the
// flag is set from the first cycle with ((d - r) >> 8) >= TIMEOUT. Probed at the core's
// wdog_timeout_o every cycle, so an off-by-one in the counter's start value shows.
TEST_F(CoreTest, WatchdogExpiresOnItsExactCycleAfterResetAndAfterARefresh) {
  auto idleUntil = [&](std::uint64_t cycle) {
    while (core.cycle() < cycle) core.tick();
  };
  auto expectExpiryAt = [&](std::uint64_t cycle, const char* what) {
    idleUntil(cycle - 1);
    EXPECT_EQ(core.top().wdog_timeout_o, 0u) << what << ": one cycle before";
    idleUntil(cycle);
    EXPECT_EQ(core.top().wdog_timeout_o, 1u) << what << ": at the cycle";
  };
  // After reset: the harness holds reset for cycles 0..3, so r = 3; TIMEOUT is 0x1680.
  expectExpiryAt(3 + 0x1680u * 256u, "after reset");
  // A power-up command clears the flag; then TIMEOUT = 8 (2048 cycles).
  EXPECT_TRUE(exchange(simnet::padded(udpTo(quadWrite(0, 0x000C0000, 1)))).empty());
  EXPECT_EQ(core.top().wdog_timeout_o, 0u);
  EXPECT_TRUE(exchange(simnet::padded(udpTo(quadWrite(3, 8, 2)))).empty());
  const std::uint64_t set = core.taken().back().last_beat + 1;
  // A plain write (PHYCTRL) 700 cycles later restarts the count: expiry 2048 cycles after it,
  // not after the TIMEOUT write.
  idleUntil(set + 700);
  EXPECT_TRUE(exchange(simnet::padded(udpTo(quadWrite(1, 0, 3)))).empty());
  const std::uint64_t refreshed = core.taken().back().last_beat + 1;
  ASSERT_LT(core.cycle(), refreshed + 2047);
  expectExpiryAt(refreshed + 8u * 256u, "after a refresh");
  EXPECT_EQ((readQuad(0) >> 23) & 1u, 1u);  // STATUS shows the latched flag
}

// The real-time block with every channel moved differently (docs/registers.md, real-time block):
// channel k (1..8) takes 5 + k forward steps at its own intervals, so QTR1 != QTR5, PERIOD, RUN and
// the counts differ from channel to channel and from field to field, and a quadlet placed in the
// wrong slot shows; an index pulse then latches a different count on each channel. Expected values
// from the quadrature table and the field formats of docs/rtl.md.
TEST_F(CoreTest, RealTimeBlockPlacesEveryFieldOfEveryChannel) {
  constexpr std::uint32_t kMax26 = 0x3FFFFFF;
  auto gap = [](int ch, int j) { return static_cast<std::uint32_t>(40 + 9 * ch + 2 * j); };
  auto maskOf = [](int position) {  // {a_up, b_up, a_dn, b_dn} of the step into `position`
    switch (position % 4) {
      case 1:
        return 0x8u;  // 00 -> 10: A rises
      case 2:
        return 0x4u;  // 10 -> 11: B rises
      case 3:
        return 0x2u;  // 11 -> 01: A falls
      default:
        return 0x1u;  // 01 -> 00: B falls
    }
  };
  for (int i = 0; i < 100; ++i) core.tick();
  std::uint64_t last_event[8] = {};
  std::uint8_t a = 0, b = 0;
  for (int ch = 0; ch < 8; ++ch) {
    const int steps = 6 + ch;  // channel ch + 1 takes 5 + (ch + 1) steps
    for (int j = 0; j < steps; ++j) {
      const int pos = j + 1;
      const bool la = pos % 4 == 1 || pos % 4 == 2;
      const bool lb = pos % 4 == 2 || pos % 4 == 3;
      a = static_cast<std::uint8_t>((a & ~(1u << ch)) | (la ? 1u << ch : 0u));
      b = static_cast<std::uint8_t>((b & ~(1u << ch)) | (lb ? 1u << ch : 0u));
      core.top().enc_a_i = a;
      core.top().enc_b_i = b;
      last_event[ch] = core.cycle();
      for (std::uint32_t n = 0; n < gap(ch, j); ++n) core.tick();
    }
  }
  // An index pulse on every channel at once latches each channel's own count.
  core.top().enc_i_i = 0xFF;
  for (int i = 0; i < 40; ++i) core.tick();
  core.top().enc_i_i = 0;
  for (int i = 0; i < 40; ++i) core.tick();
  auto r = exchange(udpTo(blockRead(0, 240, 9)));
  ASSERT_EQ(r.size(), 1u);
  auto p = simnet::udpPayload(r[0]);
  ASSERT_EQ(p.size(), 240u + 32);
  const std::uint8_t* q = &p[20];
  auto quad = [&](int i) { return get32(q + 4 * i); };
  EXPECT_EQ(quad(2), (static_cast<std::uint32_t>(a) << 24) | (static_cast<std::uint32_t>(b) << 16))
      << "DIGIN";
  for (int ch = 0; ch < 8; ++ch) {
    const int n = 6 + ch;  // events 0..n-1; event j's interval is gap(ch, j - 1) - 1
    auto qOf = [&](int j) { return gap(ch, j - 1) - 1; };
    EXPECT_EQ(quad(12 + ch), 0x800000u + static_cast<std::uint32_t>(n)) << "ENC_DATA ch" << ch + 1;
    const std::uint32_t sum = qOf(n - 1) + qOf(n - 2) + qOf(n - 3) + qOf(n - 4);
    EXPECT_EQ(quad(20 + ch), (1u << 30) | sum) << "PERIOD ch" << ch + 1;
    EXPECT_EQ(quad(28 + ch), (1u << 30) | (maskOf(n) << 26) | qOf(n - 1)) << "QTR1 ch" << ch + 1;
    EXPECT_EQ(quad(36 + ch), (1u << 30) | (maskOf(n - 4) << 26) | qOf(n - 5))
        << "QTR5 ch" << ch + 1;
    EXPECT_EQ(quad(44 + ch) & ~kMax26, 1u << 30) << "RUN ch" << ch + 1 << ": no overflow, up";
    if (ch > 0) {
      // RUN counts cycles since the channel's last event: neighbours differ by the time between.
      EXPECT_EQ((quad(44 + ch - 1) & kMax26) - (quad(44 + ch) & kMax26),
                static_cast<std::uint32_t>(last_event[ch] - last_event[ch - 1]))
          << "RUN ch" << ch << " - ch" << ch + 1;
    }
    // INDEX_LATCH: one index seen [31:28], direction up [25], no overflow [24], the count.
    EXPECT_EQ(quad(52 + ch), (1u << 28) | (1u << 25) | (0x800000u + static_cast<std::uint32_t>(n)))
        << "INDEX_LATCH ch" << ch + 1;
  }
}

}  // namespace
}  // namespace petmoco::test
