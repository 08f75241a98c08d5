// SPDX-License-Identifier: MIT
// Board-core model, 1394 side (docs/board.md sections 4-7): requests, replies, registers, real-time
// block and write, drops of the 1394 stage, watchdog.
#include <gtest/gtest.h>

#include <cstdint>
#include <initializer_list>
#include <vector>

#include "core_fixture.hpp"
#include "petmoco/model/board_core.hpp"
#include "petmoco/proto/packet.hpp"
#include "petmoco/proto/registers.hpp"
#include "petmoco/proto/rt_block.hpp"
#include "support/frames.hpp"

namespace petmoco::test {
namespace {

using model::Drop;

Bytes be32s(std::initializer_list<std::uint32_t> qs) {
  Bytes b;
  for (std::uint32_t q : qs) {
    append16(b, q >> 16);
    append16(b, q & 0xFFFF);
  }
  return b;
}

class FwTest : public CoreTest {
 protected:
  void expectDrop(const Bytes& f, Drop d) {
    const std::uint16_t before = core_.counter(static_cast<int>(d));
    send(f);
    EXPECT_EQ(last_.drop, d) << model::dropName(last_.drop) << " instead of " << model::dropName(d);
    EXPECT_EQ(core_.counter(static_cast<int>(d)), before + 1);
    EXPECT_FALSE(last_.applied);
  }
  Bytes udpTo(const Bytes& req) { return udpFrame(req, boardMacOf(kId), kBoardIp); }
  /// The UDP payload (1394 reply) of the last reply.
  Bytes replyPayload() const { return Bytes(last_.reply.begin() + 42, last_.reply.end()); }
  void expectExtraOnlyDropped(std::uint8_t dropped_count) {
    ASSERT_TRUE(last_.replied);
    const Bytes want = {0x02,
                        0x00,
                        0x00,
                        dropped_count,
                        static_cast<std::uint8_t>(rx_time_ >> 8),
                        static_cast<std::uint8_t>(rx_time_),
                        0x00,
                        0x00};
    EXPECT_EQ(replyPayload(), want);
    EXPECT_EQ(last_.reply_total_time_offset, 42 + 6);
  }
  /// 9-quadlet real-time write group for board `id`: DAC quadlets valid or not, then `ctrl`.
  static std::vector<std::uint32_t> rtGroup(unsigned id, bool valid, std::uint32_t ctrl) {
    std::vector<std::uint32_t> g;
    for (unsigned k = 0; k < 8; ++k) {
      g.push_back((valid ? 0x80000000u : 0u) | (id << 24) | (0x8000u + k));
    }
    g.push_back(ctrl);
    return g;
  }
  std::uint32_t status() { return core_.readRegister(0, ctxAt(cycle_)); }
};

TEST_F(FwTest, QuadletReadReplyHasTheExactBytes) {
  assignIp();
  rx_time_ = 0x1234;
  sendUdp(quadRead(reqHeader(kId, 4, 7)));
  ASSERT_TRUE(last_.replied);
  const Bytes payload = be32s({(0xFFD0u << 16) | (7u << 10) | (6u << 4), 0xFFC30000u, 0u,
                               0x44514C41u, 0u, 0x00000000u, 0x12340000u});
  const Bytes want =
      ethernet(kHostMac, boardMacOf(kId), 0x0800,
               ipv4(kBoardIp, kHostIp, 17, udp(kBoardIp, kHostIp, 1394, kHostPort, payload)));
  EXPECT_EQ(last_.reply, want);
  EXPECT_EQ(last_.reply.size(), 42u + 28u);
  EXPECT_EQ(last_.reply_total_time_offset, 42 + 20 + 6);
  EXPECT_EQ(inetChecksum(last_.reply, 14, 20), 0);  // the IP header checksum verifies
}

TEST_F(FwTest, QuadletReadsOfTheBoardRegisters) {
  assignIp();
  EXPECT_EQ(qread(4), 0x44514C41u);  // VERSION "DQLA"
  EXPECT_EQ(qread(7), 7u);           // FVERSION
  EXPECT_EQ(qread(0), 0x83000000u);  // STATUS: 8 channels, board 3, all off
  EXPECT_EQ(qread(11), ipReg(kBoardIp));
  EXPECT_EQ(qread(11), 0x6400FEA9u);  // 169.254.0.100 as the Rev 7 firmware stores it
  EXPECT_EQ(qread(2), 0x105u);        // PHYDATA: PHY register 1 (gap count 5) at reset
  EXPECT_EQ(qread(3), 0x1680u);       // TIMEOUT reset value
  EXPECT_EQ(qread(1), 0u);            // PHYCTRL reset
  for (unsigned a : {5u, 6u, 8u, 9u, 13u, 14u, 15u, 0x1000u, 0x1800u, 0x2000u, 0x4000u, 0x4116u,
                     0x40FFu, 0x5000u, 0xF004u}) {
    EXPECT_EQ(qread(a), 0u) << std::hex << a;
  }
  const std::uint32_t e = qread(12);  // ETHRES: V2, init ok, by UDP, link, no drops
  EXPECT_EQ(e, 0xA0180000u);
  digin_ = 0xA5C30000u;
  EXPECT_EQ(qread(10), 0xA5C30000u);
}

TEST_F(FwTest, CountersReadByQuadletAndByBlock) {
  send(Bytes(3, 0));                                                           // kShort
  send(udpFrame(quadRead(reqHeader(kId, 4)), boardMacOf(kId), kBoardIp, 99));  // kUdpPort
  send(udpFrame(quadRead(reqHeader(kId, 4)), boardMacOf(kId), kBoardIp, 98));  // kUdpPort
  EXPECT_EQ(qread(0x4103), 1u);
  EXPECT_EQ(qread(0x4100 + 14), 2u);
  EXPECT_EQ(qread(0x4100), 6u);  // 3 dropped + 2 reads + this one
  EXPECT_EQ(qread(0x4101), 3u);
  sendUdp(blockRead(reqHeader(kId, 0x4100), 4 * 22));
  const proto::Reply r = udpReply();
  ASSERT_EQ(r.length, 88);
  std::vector<std::uint32_t> got;
  for (int k = 0; k < 22; ++k) got.push_back(proto::loadBe32(r.data + 4 * k));
  std::vector<std::uint32_t> want(22, 0);
  want[0] = 8;
  want[1] = 4;
  want[3] = 1;
  want[14] = 2;
  EXPECT_EQ(got, want);
  EXPECT_EQ(qread(12) & 0xFFFF, 3u);
}

TEST_F(FwTest, BlockReadAwayFromZeroReadsRegistersAndWrapsIn16Bits) {
  assignIp();
  sendUdp(blockRead(reqHeader(kId, 1), 16));
  proto::Reply r = udpReply();
  ASSERT_EQ(r.kind, proto::ReplyKind::kBlock);
  ASSERT_EQ(r.length, 16);
  EXPECT_EQ(Bytes(r.data, r.data + 16),
            be32s({0u, 0x105u, 0x1680u, 0x44514C41u}));  // PHYDATA 0x105
  sendUdp(blockRead(reqHeader(kId, 0xFFFF), 8));
  r = udpReply();
  EXPECT_EQ(Bytes(r.data, r.data + 8), be32s({0u, 0x83000000u}));
  // Exact block reply layout: header, length, CRC 0, data, data CRC 0, extra.
  rx_time_ = 3;
  sendUdp(blockRead(reqHeader(kId, 7, 33), 4));
  const Bytes want = be32s({(0xFFD0u << 16) | (33u << 10) | (7u << 4), 0xFFC30000u, 0u, 4u << 16,
                            0u, 7u, 0u, 0u, 0x00030000u});
  EXPECT_EQ(replyPayload(), want);
  EXPECT_EQ(last_.reply_total_time_offset, 42 + 28 + 6);
}

TEST_F(FwTest, RealTimeBlockHasTheLayoutAndTheDecisionCycleState) {
  cycle_ = 5000;
  core_.reset(5000);
  assignIp();              // decided at 6000
  qwrite(0, 0x000C0000u);  // power on, at 7000
  // A known encoder state: ENC_LOAD writes on every channel, then idle cycles (lines low).
  int steps = 0;
  for (int ch = 1; ch <= 8; ++ch) {
    model::applyEncWrite(bank_, {static_cast<std::uint8_t>(ch << 4 | 4),
                                 0x800000u + 1000u * static_cast<std::uint32_t>(ch)});
    ++steps;
  }
  for (int i = 0; i < 100; ++i, ++steps) bank_.step({});
  digin_ = 0x07050300u;
  sendAt(udpTo(blockRead(reqHeader(kId, 0), 240)), 9000);
  proto::Reply r = udpReply();
  ASSERT_EQ(r.kind, proto::ReplyKind::kBlock);
  ASSERT_EQ(r.length, 240);
  EXPECT_TRUE(last_.rt_snapshot);
  std::vector<std::uint32_t> q;
  for (int k = 0; k < 60; ++k) q.push_back(proto::loadBe32(r.data + 4 * k));
  EXPECT_EQ(q[0], 9000u - 5000u - 1u);  // first after reset counts from the end of reset
  EXPECT_EQ(q[1], 0x830C0000u);
  EXPECT_EQ(q[2], 0x07050300u);
  EXPECT_EQ(q[3], 0u);
  for (int k = 0; k < 8; ++k) {
    const auto i = static_cast<std::size_t>(k);
    EXPECT_EQ(q[4 + i], 0u);                                                      // ADC
    EXPECT_EQ(q[12 + i], 0x800000u + 1000u * static_cast<std::uint32_t>(k + 1));  // ENC_DATA
    EXPECT_EQ(q[20 + i], 0x8BFFFFFFu);                        // PERIOD reset (registers.md)
    EXPECT_EQ(q[28 + i], 0x83FFFFFFu);                        // QTR1 reset
    EXPECT_EQ(q[36 + i], 0x83FFFFFFu);                        // QTR5 reset
    EXPECT_EQ(q[44 + i], static_cast<std::uint32_t>(steps));  // RUN: cycles since reset
    EXPECT_EQ(q[52 + i], 0u);                                 // INDEX_LATCH
  }
  // The same values as the petmoco block decoder sees them.
  proto::FeedbackRaw fb;
  ASSERT_EQ(proto::decodePetmocoBlock(r.data, r.length, fb), proto::CodecError::kOk);
  EXPECT_EQ(fb.channel[7].position, 0x800000u + 8000u);
  // The model does not step the bank.
  EXPECT_EQ(bank_.channel(1).run(), static_cast<std::uint32_t>(steps));
  // Next read: cycles between the two decision cycles, minus 1; more than 60 quadlets read 0.
  sendAt(udpTo(blockRead(reqHeader(kId, 0), 4 * 64)), 9500);
  r = udpReply();
  ASSERT_EQ(r.length, 256);
  EXPECT_EQ(proto::loadBe32(r.data), 499u);
  for (int k = 60; k < 64; ++k) EXPECT_EQ(proto::loadBe32(r.data + 4 * k), 0u);
  // A short real-time read is a snapshot too.
  sendAt(udpTo(blockRead(reqHeader(kId, 0), 8)), 9600);
  r = udpReply();
  ASSERT_EQ(r.length, 8);
  EXPECT_EQ(proto::loadBe32(r.data), 99u);
  // A dropped one (bus generation) is not; a broadcast one is.
  sendAt(udpTo(blockRead(reqHeader(kId, 0, 1, 0, 9), 240)), 9700);
  EXPECT_EQ(last_.drop, Drop::kFwBusGen);
  EXPECT_FALSE(last_.rt_snapshot);
  sendAt(udpTo(blockRead(reqHeader(0x3F, 0), 240)), 9800);
  r = udpReply();
  EXPECT_EQ(proto::loadBe32(r.data), 199u);
  // Saturation at 0xFFFFFFFF.
  sendAt(udpTo(blockRead(reqHeader(kId, 0), 240)), 9800 + (std::uint64_t{1} << 33));
  r = udpReply();
  EXPECT_EQ(proto::loadBe32(r.data), 0xFFFFFFFFu);
}

// Every channel moving with its own irregular edge spacing, with index pulses, so that each slot of
// the block holds a different value: the block must hold each field of each channel in its place.
TEST_F(FwTest, RealTimeBlockPutsEveryFieldOfEveryChannelInItsSlot) {
  assignIp();
  std::uint64_t phase[8] = {0, 1, 2, 3, 4, 5, 6, 7};
  std::uint64_t next[8] = {};
  for (std::uint64_t t = 0; t < 20000; ++t) {
    model::EncBankInputs in;
    for (unsigned k = 0; k < 8; ++k) {
      if (t == next[k]) {  // irregular edge spacing, 20 + k .. 30 + 3k cycles
        ++phase[k];
        next[k] = t + 20 + k + (phase[k] * 5 % 11) * (k + 3) / 3;
      }
      const std::uint64_t s = phase[k] % 4;  // 00, 10, 11, 01: A leads B
      in.a |= static_cast<std::uint32_t>(s == 1 || s == 2) << k;
      in.b |= static_cast<std::uint32_t>(s == 2 || s == 3) << k;
      in.index |= static_cast<std::uint32_t>(phase[k] % 50 < 2) << k;
    }
    bank_.step(in);
  }
  sendUdp(blockRead(reqHeader(kId, 0), 240));
  const proto::Reply r = udpReply();
  ASSERT_EQ(r.length, 240);
  auto q = [&](int i) { return proto::loadBe32(r.data + 4 * i); };
  bool qtr_differ = false;
  for (int k = 0; k < 8; ++k) {
    const model::EncChannel& c = bank_.channel(k + 1);
    EXPECT_EQ(q(12 + k), c.encData()) << k;
    EXPECT_EQ(q(20 + k), c.period()) << k;
    EXPECT_EQ(q(28 + k), c.qtr1()) << k;
    EXPECT_EQ(q(36 + k), c.qtr5()) << k;
    EXPECT_EQ(q(44 + k), c.run()) << k;
    EXPECT_EQ(q(52 + k), c.indexLatch()) << k;
    qtr_differ = qtr_differ || c.qtr1() != c.qtr5();
    // The channels really differ (otherwise the test would not see a swap).
    if (k > 0) {
      EXPECT_NE(c.encData(), bank_.channel(k).encData());
      EXPECT_NE(c.period(), bank_.channel(k).period());
    }
    EXPECT_TRUE(c.state().idx_valid) << "no index edge on channel " << k + 1;
  }
  EXPECT_TRUE(qtr_differ);
}

TEST_F(FwTest, ChannelRegisterReadsComeFromTheBankAndWritesAreReturnedInOrder) {
  assignIp();
  model::applyEncWrite(bank_, {0x14, 0x00ABCDEFu});
  EXPECT_EQ(qread(0x0015), 0x00ABCDEFu);  // ENC_DATA ch1
  EXPECT_EQ(qread(0x0014), 0x00ABCDEFu);  // ENC_LOAD ch1
  EXPECT_EQ(qread(0x001A), 1u);           // RUN ch1: one edge since reset
  EXPECT_EQ(qread(0x0096), 0u);           // channel 9 does not exist
  qwrite(0x0024, 0x00123456u);
  ASSERT_EQ(last_.enc_writes.size(), 1u);
  EXPECT_EQ(last_.enc_writes[0].addr, 0x24);
  EXPECT_EQ(last_.enc_writes[0].data, 0x00123456u);
  EXPECT_EQ(bank_.channel(2).encData(), 0x800000u);  // not applied by the model
  model::applyEncWrite(bank_, last_.enc_writes[0]);
  EXPECT_EQ(bank_.channel(2).encData(), 0x123456u);
  // A block write across board and channel registers: board writes applied, channel writes to
  // ENC_LOAD and INDEX_STATUS returned, the other channel offsets ignored.
  std::vector<std::uint32_t> data;
  for (std::uint32_t k = 0; k < 27; ++k) data.push_back(0x100u + k);  // 0x0003 .. 0x001D
  sendUdp(blockWrite(reqHeader(kId, 0x0003), data));
  EXPECT_TRUE(last_.applied);
  EXPECT_EQ(core_.timeout(), 0x100);     // 0x0003 TIMEOUT
  EXPECT_EQ(core_.ipAddress(), 0x108u);  // 0x000B IPADDR
  ASSERT_EQ(last_.enc_writes.size(), 2u);
  EXPECT_EQ(last_.enc_writes[0].addr, 0x14);
  EXPECT_EQ(last_.enc_writes[0].data, 0x100u + 0x11u);
  EXPECT_EQ(last_.enc_writes[1].addr, 0x1C);
  EXPECT_EQ(last_.enc_writes[1].data, 0x100u + 0x19u);
  // Address bits [11:8] are not decoded in the main space (Rev 7): 0x0F24 is 0x0024.
  qwrite(0x0F24, 0x00654321u);
  ASSERT_EQ(last_.enc_writes.size(), 1u);
  EXPECT_EQ(last_.enc_writes[0].addr, 0x24);
  model::applyEncWrite(bank_, last_.enc_writes[0]);
  EXPECT_EQ(qread(0x0125), 0x00654321u);  // ENC_DATA ch2 through an alias
  EXPECT_EQ(qread(0x0115), qread(0x0015));
  // Channels 9-15, other offsets and other spaces are not written.
  qwrite(0x0094, 1);
  EXPECT_TRUE(last_.enc_writes.empty());
  qwrite(0x0015, 1);
  EXPECT_TRUE(last_.enc_writes.empty());
  qwrite(0x1014, 1);
  EXPECT_TRUE(last_.enc_writes.empty());
  qwrite(0x1800, 0x00010001u);
  EXPECT_TRUE(last_.enc_writes.empty());
}

TEST_F(FwTest, BoardRegistersAreAliasedThroughBits11To8) {
  assignIp();
  EXPECT_EQ(qread(0x0104), 0x44514C41u);
  EXPECT_EQ(qread(0x0A07), 7u);
  qwrite(0x0F0B, 0x01020304u);
  EXPECT_EQ(core_.ipAddress(), 0x01020304u);
  qwrite(0x0503, 0x22);
  EXPECT_EQ(qread(3), 0x22u);
  qwrite(0x4103, 9);  // counters are read-only
  EXPECT_EQ(qread(0x4103), 0u);
  qwrite(0x3001, 9);  // other spaces are not written
  EXPECT_EQ(qread(1), 0u);
}

TEST_F(FwTest, StatusWritesAreMaskValuePairs) {
  assignIp();
  qwrite(0, 0x00000F0Fu);  // amps without power: forced off
  EXPECT_EQ(status(), 0x83000000u);
  qwrite(0, 0x000C0000u);  // power on
  EXPECT_EQ(status(), 0x830C0000u);
  EXPECT_TRUE(core_.powerEnabled());
  qwrite(0, 0x00000F0Fu);  // now the amps go on
  EXPECT_EQ(status(), 0x830C0F0Fu);
  EXPECT_EQ(core_.ampEnables(cycle_), 0xF);
  qwrite(0, 0x00000201u);  // mask amp 2 only, value 0 for it (value bit 0 is not masked)
  EXPECT_EQ(status(), 0x830C0D0Du);
  qwrite(0, 0x00030000u);  // relay on
  EXPECT_EQ(status(), 0x830F0D0Du);
  EXPECT_TRUE(core_.relayOn());
  qwrite(0, 0x00300000u);  // reboot request: ignored
  EXPECT_EQ(status(), 0x830F0D0Du);
  qwrite(0, 0x00050000u);  // values without masks change nothing
  EXPECT_EQ(status(), 0x830F0D0Du);
  qwrite(0, 0x00020000u);  // relay off
  EXPECT_FALSE(core_.relayOn());
  qwrite(0, 0x00080000u);  // power off
  EXPECT_FALSE(core_.powerEnabled());
  qwrite(0, 0x000C0F0Fu);  // power on and amps in one write: amps forced off (power was off)
  EXPECT_TRUE(core_.powerEnabled());
  EXPECT_EQ(status() & 0xF0Fu, 0u);
  EXPECT_EQ(qread(0), status());
}

TEST_F(FwTest, TimeoutIpaddrAndPhyctrlWritesReadBack) {
  assignIp();
  qwrite(3, 0xABCD1234u);
  EXPECT_EQ(qread(3), 0x1234u);
  EXPECT_EQ(core_.timeout(), 0x1234);
  qwrite(1, 0xDEADBEEFu);
  EXPECT_EQ(qread(1), 0xDEADBEEFu);
  EXPECT_EQ(qread(2), 0x105u);  // PHYDATA is not writable (0xDEADBEEF: a PHY write to register 14)
  qwrite(2, 9);
  EXPECT_EQ(qread(2), 0x105u);
  qwrite(4, 9);  // VERSION is not writable
  EXPECT_EQ(qread(4), 0x44514C41u);
  // Block write away from 0: quadlet writes to addr, addr+1, ...
  sendUdp(blockWrite(reqHeader(kId, 1), {0x77u, 0x0u, 0x0042u}));
  EXPECT_TRUE(last_.applied);
  EXPECT_EQ(qread(1), 0x77u);
  EXPECT_EQ(qread(3), 0x42u);
  const Ip ip2{192, 168, 1, 7};
  sendUdp(blockWrite(reqHeader(kId, 11), {ipReg(ip2)}));
  EXPECT_EQ(core_.ipAddress(), ipReg(ip2));
}

// fpgatest 'f' and discovery (mechatronics-software FpgaIO::ReadFirewirePhy/WriteFirewirePhy):
// PHYCTRL = addr requests a read of PHY register addr, PHYDATA returns {addr in [11:8], value};
// PHYCTRL = 0x1000 | addr << 8 | data writes it.
TEST_F(FwTest, PhyRegisterReadsEchoTheAddressAsTheStockHostChecks) {
  assignIp();
  for (unsigned addr = 0; addr < 16; ++addr) {
    qwrite(1, addr);
    const std::uint32_t r = qread(2);
    EXPECT_EQ((r >> 8) & 0xFu, addr) << "ReadFirewirePhy: read addr, expected " << addr;
    EXPECT_EQ(r >> 12, 0u);
    const std::uint32_t want = addr == 0   ? static_cast<std::uint32_t>(kId) << 2
                               : addr == 1 ? 5u
                                           : 0u;
    EXPECT_EQ(r & 0xFFu, want) << "PHY register " << addr;
  }
  qwrite(1, 0x1100u | 0x3Fu);  // the host's gap-count write (OptimizeFirewireGapCount)
  qwrite(1, 1);
  EXPECT_EQ(qread(2), 0x13Fu);
  qwrite(1, 0x1205u);  // a write to another register changes nothing it reads
  qwrite(1, 2);
  EXPECT_EQ(qread(2), 0x200u);
  EXPECT_EQ(qread(1), 2u);  // PHYCTRL reads back as written
}

TEST_F(FwTest, RealTimeWriteUnicastFollowsTheStatusRule) {
  assignIp();
  // Valid DAC quadlets and a non-zero control quadlet: written.
  sendUdp(blockWrite(reqHeader(kId, 0), rtGroup(kId, true, 0x000C0000u)));
  EXPECT_TRUE(last_.applied);
  EXPECT_TRUE(core_.powerEnabled());
  // Valid DAC quadlets and a zero control quadlet: STATUS untouched.
  sendUdp(blockWrite(reqHeader(kId, 0), rtGroup(kId, true, 0)));
  EXPECT_TRUE(core_.powerEnabled());
  // No valid DAC quadlet: the control quadlet is written (power off).
  sendUdp(blockWrite(reqHeader(kId, 0), rtGroup(kId, false, 0x00080000u)));
  EXPECT_FALSE(core_.powerEnabled());
  // Only [19:0] are used; the DAC quadlets' board id does not matter for a unicast write.
  sendUdp(blockWrite(reqHeader(kId, 0), rtGroup(9, true, 0xFFFF0000u)));
  EXPECT_TRUE(core_.powerEnabled());
  EXPECT_TRUE(core_.relayOn());
  // Only the first 9 quadlets are used.
  std::vector<std::uint32_t> q = rtGroup(kId, true, 0x00020000u);  // relay off
  const std::vector<std::uint32_t> second = rtGroup(kId, true, 0x00080000u);
  q.insert(q.end(), second.begin(), second.end());
  sendUdp(blockWrite(reqHeader(kId, 0), q));
  EXPECT_FALSE(core_.relayOn());
  EXPECT_TRUE(core_.powerEnabled());
  // Fewer than 9 quadlets: nothing.
  std::vector<std::uint32_t> eight = rtGroup(kId, false, 0);
  eight.resize(8);
  eight[7] = 0x00080000u;
  sendUdp(blockWrite(reqHeader(kId, 0), eight));
  EXPECT_TRUE(last_.applied);
  EXPECT_TRUE(core_.powerEnabled());
  // Amp enables through the real-time write (power already on).
  sendUdp(blockWrite(reqHeader(kId, 0), rtGroup(kId, true, 0x00000505u)));
  EXPECT_EQ(core_.ampEnables(cycle_), 0x5);
  EXPECT_TRUE(last_.enc_writes.empty());
}

TEST_F(FwTest, RealTimeWriteBroadcastUsesTheGroupWithOurBoardId) {
  assignIp();
  std::vector<std::uint32_t> q = rtGroup(1, true, 0x000C0000u);  // power on, for board 1
  for (auto g : {rtGroup(kId, true, 0x00030000u), rtGroup(5, false, 0x000C0000u)}) {
    q.insert(q.end(), g.begin(), g.end());
  }
  sendUdp(blockWrite(reqHeader(0x3F, 0), q));
  EXPECT_TRUE(last_.applied);
  EXPECT_TRUE(core_.relayOn());
  EXPECT_FALSE(core_.powerEnabled());
  // No group for us: ignored.
  std::vector<std::uint32_t> none = rtGroup(1, false, 0x00020000u);
  const std::vector<std::uint32_t> g2 = rtGroup(2, false, 0x00020000u);
  none.insert(none.end(), g2.begin(), g2.end());
  sendUdp(blockWrite(reqHeader(0x3F, 0), none));
  EXPECT_TRUE(core_.relayOn());
  // The first matching group wins.
  std::vector<std::uint32_t> two = rtGroup(kId, false, 0x00020000u);
  const std::vector<std::uint32_t> g3 = rtGroup(kId, false, 0x00030000u);
  two.insert(two.end(), g3.begin(), g3.end());
  sendUdp(blockWrite(reqHeader(0x3F, 0), two));
  EXPECT_FALSE(core_.relayOn());
}

TEST_F(FwTest, ShortTcodeAndLengthDropsOfThe1394Stage) {
  assignIp();
  Bytes qr = quadRead(reqHeader(kId, 4));
  expectDrop(udpTo(Bytes(qr.begin(), qr.begin() + 17)), Drop::kFwShort);  // 15-byte packet
  expectDrop(udpTo(Bytes(qr.begin(), qr.begin() + 1)), Drop::kFwShort);
  for (unsigned t : {2u, 3u, 6u, 7u, 8u, 10u, 15u}) {
    Bytes bad = qr;
    bad[2 + 3] = static_cast<std::uint8_t>(t << 4);
    expectDrop(udpTo(bad), Drop::kFwTcode);
  }
  const Bytes qw = quadWrite(reqHeader(kId, 1), 5);
  expectDrop(udpTo(Bytes(qw.begin(), qw.begin() + 2 + 19)), Drop::kFwLength);
  const Bytes br = blockRead(reqHeader(kId, 0), 8);
  expectDrop(udpTo(Bytes(br.begin(), br.begin() + 2 + 19)), Drop::kFwLength);
  for (unsigned n : {0u, 6u, 2u}) {
    Bytes bad = br;
    bad[2 + 12] = static_cast<std::uint8_t>(n >> 8);
    bad[2 + 13] = static_cast<std::uint8_t>(n);
    expectDrop(udpTo(bad), Drop::kFwLength);
  }
  const Bytes bw = blockWrite(reqHeader(kId, 1), {1u, 2u});  // 2 + 20 + 8 + 4
  expectDrop(udpTo(Bytes(bw.begin(), bw.begin() + 2 + 27)), Drop::kFwLength);
  Bytes bw0 = bw;
  bw0[2 + 13] = 0;
  bw0[2 + 12] = 0;
  expectDrop(udpTo(bw0), Drop::kFwLength);
  // The data CRC is not needed: 20 + N bytes are enough. A 16-byte QREAD is fine.
  send(udpTo(Bytes(bw.begin(), bw.begin() + 2 + 28)));
  EXPECT_TRUE(last_.applied);
  EXPECT_EQ(qread(1), 1u);
  EXPECT_EQ(qr.size(), 18u);
}

TEST_F(FwTest, DestinationBusNodeAndBusGenerationRules) {
  assignIp();
  Bytes qr = quadRead(reqHeader(kId, 4));
  qr[2] = 0xFF;
  qr[3] = static_cast<std::uint8_t>(0x00 | kId);  // bus 0x3FC
  expectDrop(udpTo(qr), Drop::kFwDestBus);
  EXPECT_FALSE(last_.replied);
  EXPECT_NE(qread(12) & (1u << 25), 0u);
  // Other nodes: silent.
  for (unsigned node : {0u, 2u, 4u, 15u, 16u, 0x3Eu}) {
    expectDrop(udpTo(quadRead(reqHeader(node, 4))), Drop::kFwNotOurNode);
    EXPECT_FALSE(last_.replied);
  }
  // Our node and the broadcast node are answered, the reply's source node is ours.
  for (unsigned node : {static_cast<unsigned>(kId), 0x3Fu}) {
    sendUdp(quadRead(reqHeader(node, 0, 21)));
    const proto::Reply r = udpReply();
    proto::ReplyExpectation ex;
    ex.tl = 21;
    ex.node = static_cast<std::uint8_t>(kId);
    EXPECT_EQ(proto::matchReply(r, ex), proto::CodecError::kOk);
    EXPECT_EQ(r.header.source_node, kId);
  }
  // A non-zero generation on a unicast read: dropped, answered by extra data only.
  const std::uint8_t dropped = static_cast<std::uint8_t>(qread(12) + 1);  // ETHRES count + this
  sendUdp(quadRead(reqHeader(kId, 4, 1, 0, 1)));
  EXPECT_EQ(last_.drop, Drop::kFwBusGen);
  expectExtraOnlyDropped(dropped);
  sendUdp(blockRead(reqHeader(kId, 0, 1, 0, 200), 240));
  EXPECT_EQ(last_.drop, Drop::kFwBusGen);
  expectExtraOnlyDropped(static_cast<std::uint8_t>(dropped + 1));
  // A write with a non-zero generation: dropped, no reply, not applied.
  expectDrop(udpTo(quadWrite(reqHeader(kId, 1, 1, 0, 1), 0x99)), Drop::kFwBusGen);
  EXPECT_FALSE(last_.replied);
  EXPECT_EQ(qread(1), 0u);
  // Broadcasts skip the generation check.
  sendUdp(quadRead(reqHeader(0x3F, 4, 1, 1, 7)));
  EXPECT_EQ(last_.drop, Drop::kNone);
  EXPECT_EQ(udpReply().quadlet, 0x44514C41u);
  sendUdp(quadWrite(reqHeader(0x3F, 1, 1, 1, 7), 0x55));
  EXPECT_TRUE(last_.applied);
  EXPECT_EQ(qread(1), 0x55u);
  EXPECT_EQ(core_.counter(static_cast<int>(Drop::kFwBusGen)), 3);
}

TEST_F(FwTest, TooLongBlockReadGetsAnExtraOnlyReply) {
  assignIp();
  sendUdp(blockRead(reqHeader(kId, 0), 1444));
  EXPECT_EQ(last_.drop, Drop::kFwTooLong);
  EXPECT_EQ(core_.counter(static_cast<int>(Drop::kFwTooLong)), 1);
  expectExtraOnlyDropped(1);
  sendUdp(blockRead(reqHeader(0x3F, 0x10), 2024));
  EXPECT_EQ(last_.drop, Drop::kFwTooLong);
  sendUdp(blockRead(reqHeader(kId, 0x10), 1440));  // the largest: a 1472-byte UDP payload
  EXPECT_EQ(last_.drop, Drop::kNone);
  EXPECT_EQ(last_.reply.size(), 42u + 1472u);
  EXPECT_EQ(udpReply().length, 1440);
  // A long block write is not limited by that rule.
  sendUdp(blockWrite(reqHeader(kId, 0x20), std::vector<std::uint32_t>(362, 0)));
  EXPECT_TRUE(last_.applied);
  // 0x0020..0x0189: channels 2-8 of 0x00xx (14 writes) and 0x0114..0x0184 (15: 0x018C is past
  // the end), offsets 4 and 12 only.
  EXPECT_EQ(last_.enc_writes.size(), 29u);
}

TEST_F(FwTest, RawEthernetRequestsGetRawReplies) {
  assignIp();
  const Bytes req = quadRead(reqHeader(kId, 4, 11));
  send(pad60(ethernet(boardMacOf(kId), kHostMac, static_cast<unsigned>(req.size()), req)));
  ASSERT_TRUE(last_.replied);
  EXPECT_EQ(last_.drop, Drop::kNone);
  ASSERT_EQ(last_.reply.size(), 14u + 28u);
  const Bytes head(last_.reply.begin(), last_.reply.begin() + 14);
  Bytes want_head;
  appendArr(want_head, kHostMac);
  appendArr(want_head, boardMacOf(kId));
  append16(want_head, 28);
  EXPECT_EQ(head, want_head);
  proto::Reply r;
  ASSERT_EQ(proto::decodeReply(last_.reply.data() + 14, 28, r), proto::CodecError::kOk);
  EXPECT_EQ(r.quadlet, 0x44514C41u);
  EXPECT_EQ(r.header.tl, 11);
  EXPECT_EQ(last_.reply_total_time_offset, 14 + 20 + 6);
  // ETHRES [20]: the last request came by raw Ethernet; by UDP it is set again.
  const Bytes er = quadRead(reqHeader(kId, 12));
  send(pad60(ethernet(kBroadcastMac, kHostMac, 0, er)));
  ASSERT_TRUE(last_.replied);
  EXPECT_EQ(proto::loadBe32(last_.reply.data() + 14 + 12) & (1u << 20), 0u);
  EXPECT_NE(qread(12) & (1u << 20), 0u);
  // Raw block read: EtherType field = 32 + N; raw writes; raw short packets.
  const Bytes br = blockRead(reqHeader(kId, 0), 240);
  send(pad60(ethernet(boardMacOf(kId), kHostMac, 22, br)));
  ASSERT_TRUE(last_.replied);
  EXPECT_EQ(proto::loadBe16(last_.reply.data() + 12), 272);
  EXPECT_EQ(last_.reply.size(), 14u + 272u);
  send(pad60(ethernet(boardMacOf(kId), kHostMac, 22, quadWrite(reqHeader(kId, 1), 0x31))));
  EXPECT_TRUE(last_.applied);
  EXPECT_EQ(qread(1), 0x31u);
  const std::uint16_t shorts = core_.counter(static_cast<int>(Drop::kFwShort));
  send(ethernet(boardMacOf(kId), kHostMac, 17, Bytes(req.begin(), req.begin() + 17)));
  EXPECT_EQ(last_.drop, Drop::kFwShort);
  EXPECT_EQ(core_.counter(static_cast<int>(Drop::kFwShort)), shorts + 1);
}

TEST_F(FwTest, WatchdogTimesOutAfterTimeoutTimes256Cycles) {
  assignIp();
  sendAt(udpTo(quadWrite(reqHeader(kId, 3), 2)), 10000);  // TIMEOUT = 2, refresh at 10000
  EXPECT_FALSE(core_.watchdogTimeout(10000 + 511));
  EXPECT_TRUE(core_.watchdogTimeout(10000 + 512));
  // Refreshed by any write; reads do not refresh.
  sendAt(udpTo(quadWrite(reqHeader(kId, 0x1800), 1)), 10400);
  sendAt(udpTo(quadRead(reqHeader(kId, 4))), 10700);
  EXPECT_FALSE(core_.watchdogTimeout(10400 + 511));
  EXPECT_TRUE(core_.watchdogTimeout(10400 + 512));
  // By a real-time write, even one of fewer than 9 quadlets, and by a block write.
  sendAt(udpTo(blockWrite(reqHeader(kId, 0), {0u, 0u})), 10900);
  EXPECT_FALSE(core_.watchdogTimeout(10900 + 511));
  EXPECT_TRUE(core_.watchdogTimeout(10900 + 512));
  sendAt(udpTo(blockWrite(reqHeader(kId, 1), {0u})), 11300);
  EXPECT_FALSE(core_.watchdogTimeout(11300 + 511));
  // A dropped write does not refresh.
  sendAt(udpTo(quadWrite(reqHeader(kId, 1, 1, 0, 5), 0)), 11700);
  EXPECT_EQ(last_.drop, Drop::kFwBusGen);
  EXPECT_TRUE(core_.watchdogTimeout(11300 + 512));
}

TEST_F(FwTest, WatchdogLatchesForcesAmpsOffAndIsClearedByPowerUp) {
  assignIp();
  sendAt(udpTo(quadWrite(reqHeader(kId, 0), 0x000C0000u)), 20000);
  sendAt(udpTo(quadWrite(reqHeader(kId, 0), 0x00000F0Fu)), 20100);
  sendAt(udpTo(quadWrite(reqHeader(kId, 3), 1)), 20200);  // TIMEOUT = 1: 256 cycles
  EXPECT_EQ(core_.ampEnables(20200 + 255), 0xF);
  EXPECT_EQ(core_.ampEnables(20200 + 256), 0x0);
  // In the real-time block at a later decision cycle: [23] set, amps off, power unchanged.
  sendAt(udpTo(blockRead(reqHeader(kId, 0), 8)), 21000);
  const proto::Reply r = udpReply();
  EXPECT_EQ(proto::loadBe32(r.data + 4), 0x838C0000u);
  EXPECT_TRUE(core_.powerEnabled());
  // A plain write refreshes the counter but the flag stays until a power-up command.
  sendAt(udpTo(quadWrite(reqHeader(kId, 1), 0)), 21100);
  EXPECT_TRUE(core_.watchdogTimeout(21101));
  EXPECT_EQ(core_.readRegister(0, ctxAt(21101)) & (1u << 23), 1u << 23);
  // Power-up by [19:18] = 11: clears the flag and the counter; the amps stay off.
  sendAt(udpTo(quadWrite(reqHeader(kId, 0), 0x000C0000u)), 22000);
  EXPECT_FALSE(core_.watchdogTimeout(22000 + 255));
  EXPECT_TRUE(core_.watchdogTimeout(22000 + 256));
  EXPECT_EQ(core_.ampEnables(22001), 0);
  // Power-up by an amp mask: clears the flag, and the amps go on (power is on).
  sendAt(udpTo(quadWrite(reqHeader(kId, 0), 0x00000303u)), 23000);
  EXPECT_FALSE(core_.watchdogTimeout(23000 + 100));
  EXPECT_EQ(core_.ampEnables(23000 + 100), 0x3);
  // A write frame arriving when the count has already reached the period latches first.
  sendAt(udpTo(quadWrite(reqHeader(kId, 1), 0)), 23000 + 256);
  EXPECT_TRUE(core_.watchdogTimeout(23000 + 257));
  EXPECT_EQ(core_.ampEnables(23000 + 257), 0);
}

TEST_F(FwTest, WatchdogResetPeriodZeroPeriodAndSaturation) {
  // After reset at cycle 0: TIMEOUT 0x1680 = 30 ms = 0x1680 * 256 cycles.
  EXPECT_FALSE(core_.watchdogTimeout(0x1680u * 256u - 1u));
  EXPECT_TRUE(core_.watchdogTimeout(0x1680u * 256u));
  assignIp();
  sendAt(udpTo(quadWrite(reqHeader(kId, 3), 0)), 50000);
  EXPECT_FALSE(core_.watchdogTimeout(50000 + (std::uint64_t{1} << 40)));
  sendAt(udpTo(quadWrite(reqHeader(kId, 3), 0xFFFF)), 60000);
  EXPECT_FALSE(core_.watchdogTimeout(60000 + 0xFFFEFF));
  EXPECT_TRUE(core_.watchdogTimeout(60000 + 0xFFFF00));
  EXPECT_TRUE(core_.watchdogTimeout(60000 + (std::uint64_t{1} << 30)));  // saturated, not wrapped
}

// The stock host's first seven discovery datagrams (BasePort::ScanNodes): what the stock host sends
// and what it needs back.
TEST_F(FwTest, StockDiscoverySequenceGetsTheAnswersTheHostNeeds) {
  const Ip bcast_ip{169, 254, 255, 255};  // dvrkBroadcastAddress(169.254.0.100)
  auto bcastFrame = [&](const Bytes& req) { return udpFrame(req, kBroadcastMac, bcast_ip); };
  auto bcastRead = [&](unsigned addr, unsigned tl) {
    send(bcastFrame(quadRead(reqHeader(0x3F, addr, tl, proto::kFwCtrlNoForward, 0))));
    const proto::Reply r = udpReply();
    proto::ReplyExpectation ex;
    ex.tl = static_cast<std::uint8_t>(tl);
    ex.node = 0x3F;
    EXPECT_EQ(proto::matchReply(r, ex), proto::CodecError::kOk);
    EXPECT_EQ(r.extra.bus_generation, 0);
    EXPECT_EQ(r.extra.flags, 0);
    return r.quadlet;
  };
  // 1: the host's in_addr to IP_ADDR, broadcast.
  send(bcastFrame(quadWrite(reqHeader(0x3F, 11, 1, proto::kFwCtrlNoForward, 0), 0x6400FEA9u)));
  EXPECT_TRUE(last_.applied);
  EXPECT_FALSE(last_.replied);
  EXPECT_EQ(core_.ipAddress(), ipReg(kBoardIp));
  // 2: hardware version.
  EXPECT_EQ(bcastRead(4, 2), proto::kHardwareVersionDqla);
  // 3: PHY request.
  send(bcastFrame(quadWrite(reqHeader(0x3F, 1, 3, 0, 0), 0)));
  EXPECT_TRUE(last_.applied);
  EXPECT_FALSE(last_.replied);
  // 4: status with the board id in [27:24] ("hub board"), 8 channels in [31:28].
  const std::uint32_t st = bcastRead(0, 4);
  EXPECT_EQ((st >> 24) & 0xF, static_cast<unsigned>(kId));
  EXPECT_EQ(st >> 28, 8u);
  // 5: firmware version.
  EXPECT_EQ(bcastRead(7, 5), 7u);
  // 6: ETH status: V2 (bit 31, bits 31:30 = 10 so not V3) -> bridge mode.
  const std::uint32_t eth = bcastRead(12, 6);
  EXPECT_EQ(eth >> 30, 2u);
  // The host now talks to 169.254.0.100: its ARP is answered with our MAC.
  send(arpRequest(kBoardIp));
  ASSERT_TRUE(last_.replied);
  const Mac ours = boardMacOf(kId);
  EXPECT_EQ(Bytes(last_.reply.begin() + 22, last_.reply.begin() + 28),
            Bytes(ours.begin(), ours.end()));
  // 7: per node 0..15, unicast: version; then for ours 7, 12, 0, 15.
  unsigned tl = 7;
  int found = 0;
  for (unsigned node = 0; node < 16; ++node) {
    send(udpFrame(quadRead(reqHeader(node, 4, tl, 0, 0)), boardMacOf(kId), kBoardIp));
    if (node != static_cast<unsigned>(kId)) {
      EXPECT_FALSE(last_.replied) << node;
      EXPECT_EQ(last_.drop, Drop::kFwNotOurNode);
      ++tl;
      continue;
    }
    ++found;
    const std::uint32_t want[] = {proto::kHardwareVersionDqla, 7u, 0u, 0u, 0u};
    const unsigned addrs[] = {4u, 7u, 12u, 0u, 15u};
    for (int i = 0; i < 5; ++i) {
      if (i > 0)
        send(udpFrame(quadRead(reqHeader(node, addrs[i], tl, 0, 0)), boardMacOf(kId), kBoardIp));
      const proto::Reply r = udpReply();
      proto::ReplyExpectation ex;
      ex.tl = static_cast<std::uint8_t>(tl);
      ex.node = static_cast<std::uint8_t>(node);
      EXPECT_EQ(proto::matchReply(r, ex), proto::CodecError::kOk);
      if (addrs[i] == 12) {
        EXPECT_EQ(r.quadlet >> 31, 1u);
      } else if (addrs[i] == 0) {
        EXPECT_EQ((r.quadlet >> 24) & 0xF, static_cast<unsigned>(kId));
      } else {
        EXPECT_EQ(r.quadlet, want[i]) << addrs[i];  // 15: REG_DEBUG must read 0
      }
      // The reply goes back to the host's address and port from 169.254.0.100:1394.
      EXPECT_EQ(Bytes(last_.reply.begin() + 26, last_.reply.begin() + 30),
                Bytes(kBoardIp.begin(), kBoardIp.end()));
      EXPECT_EQ(Bytes(last_.reply.begin() + 30, last_.reply.begin() + 34),
                Bytes(kHostIp.begin(), kHostIp.end()));
      EXPECT_EQ(proto::loadBe16(last_.reply.data() + 34), 1394);
      EXPECT_EQ(proto::loadBe16(last_.reply.data() + 36), kHostPort);
      ++tl;
    }
  }
  EXPECT_EQ(found, 1);
}

}  // namespace
}  // namespace petmoco::test
