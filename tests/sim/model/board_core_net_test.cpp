// SPDX-License-Identifier: MIT
// Board-core model, network side (docs/board.md sections 2, 3 and 5): drops, ARP, ICMP, IP rules.
#include <gtest/gtest.h>

#include <cstdint>

#include "core_fixture.hpp"
#include "petmoco/error.hpp"
#include "petmoco/model/board_core.hpp"
#include "support/frames.hpp"

namespace petmoco::test {
namespace {

using model::Drop;

class NetTest : public CoreTest {
 protected:
  /// Sends `f`, expects drop `d` (no reply), its counter +1 and the ETHRES sum +1.
  void expectDrop(const Bytes& f, Drop d, bool mac_error = false) {
    const int k = static_cast<int>(d);
    const std::uint16_t before = core_.counter(k);
    const std::uint32_t sum_before = core_.readRegister(12, ctxAt(cycle_)) & 0xFFFF;
    send(f, mac_error);
    EXPECT_EQ(last_.drop, d) << model::dropName(last_.drop) << " instead of " << model::dropName(d);
    EXPECT_FALSE(last_.replied);
    EXPECT_TRUE(last_.reply.empty());
    EXPECT_EQ(core_.counter(k), before + 1) << model::dropName(d);
    EXPECT_EQ(core_.readRegister(12, ctxAt(cycle_)) & 0xFFFF, sum_before + 1);
  }
  Bytes goodRead() { return udpFrame(quadRead(reqHeader(kId, 4)), boardMacOf(kId), kBoardIp); }
};

TEST_F(NetTest, MacErrorShortAndLongFramesAreDroppedInThatOrder) {
  Bytes f = goodRead();
  expectDrop(f, Drop::kMacError, true);       // tuser wins over everything
  expectDrop(Bytes(13, 0xFF), Drop::kShort);  // 13 bytes
  expectDrop(Bytes(5, 0x00), Drop::kShort, false);
  expectDrop(Bytes(13, 0xFF), Drop::kMacError, true);
  Bytes longf = f;
  longf.resize(1519, 0);
  expectDrop(longf, Drop::kLong);
  // ETHRES [28]: MAC/length error seen.
  EXPECT_NE(core_.readRegister(12, ctxAt(cycle_)) & (1u << 28), 0u);
  // 1518 bytes is not too long: answered.
  Bytes ok = f;
  ok.resize(1518, 0);
  send(ok);
  EXPECT_EQ(last_.drop, Drop::kNone);
  EXPECT_TRUE(last_.replied);
}

TEST_F(NetTest, OnlyOurMacAndBroadcastAreTaken) {
  expectDrop(udpFrame(quadRead(reqHeader(kId, 4)), boardMacOf(kId + 1), kBoardIp),
             Drop::kNotOurMac);
  Mac multicast{0x01, 0x00, 0x5E, 0x00, 0x00, 0x64};
  expectDrop(udpFrame(quadRead(reqHeader(kId, 4)), multicast, kBoardIp), Drop::kNotOurMac);
  send(udpFrame(quadRead(reqHeader(kId, 4)), kBroadcastMac, kBoardIp));
  EXPECT_TRUE(last_.replied);
  send(goodRead());
  EXPECT_TRUE(last_.replied);
}

TEST_F(NetTest, UnknownEtherTypesAreDropped) {
  for (unsigned type : {1024u, 0x86DDu, 0x8100u, 0x0805u, 0xFFFFu}) {
    expectDrop(pad60(ethernet(boardMacOf(kId), kHostMac, type, Bytes(46, 0))), Drop::kEtherType);
  }
}

TEST_F(NetTest, BadIpv4HeadersAreDropped) {
  const Bytes udp_part = udp(kHostIp, kBoardIp, kHostPort, 1394, quadRead(reqHeader(kId, 4)));
  auto frame = [&](const IpOpts& o) {
    return pad60(
        ethernet(boardMacOf(kId), kHostMac, 0x0800, ipv4(kHostIp, kBoardIp, 17, udp_part, o)));
  };
  IpOpts v6;
  v6.version_ihl = 0x65;
  expectDrop(frame(v6), Drop::kIpHeader);
  IpOpts ihl6;
  ihl6.version_ihl = 0x46;
  expectDrop(frame(ihl6), Drop::kIpHeader);
  IpOpts mf;
  mf.flags_frag = 0x2000;
  expectDrop(frame(mf), Drop::kIpHeader);
  IpOpts off;
  off.flags_frag = 0x0001;
  expectDrop(frame(off), Drop::kIpHeader);
  IpOpts toolong;  // total length one more than the frame holds (frame of 60 bytes: 46)
  toolong.total_len_delta = 46 - static_cast<int>(20 + udp_part.size()) + 1;
  expectDrop(frame(toolong), Drop::kIpHeader);
  IpOpts under20;
  under20.total_len_delta = -static_cast<int>(udp_part.size()) - 1;  // 19
  expectDrop(frame(under20), Drop::kIpHeader);
  // Fewer than 34 bytes.
  Bytes shortf = ethernet(boardMacOf(kId), kHostMac, 0x0800, Bytes(19, 0x45));
  expectDrop(shortf, Drop::kIpHeader);
  IpOpts bad;
  bad.bad_checksum = true;
  expectDrop(frame(bad), Drop::kIpChecksum);
  EXPECT_NE(core_.readRegister(12, ctxAt(cycle_)) & (1u << 27), 0u);
  // DF set is fine, and the padding after the datagram is ignored.
  IpOpts df;
  df.flags_frag = 0x4000;
  send(frame(df));
  EXPECT_TRUE(last_.replied);
}

TEST_F(NetTest, OtherIpProtocolsAreDropped) {
  expectDrop(
      pad60(ethernet(boardMacOf(kId), kHostMac, 0x0800, ipv4(kHostIp, kBoardIp, 6, Bytes(20, 0)))),
      Drop::kIpProtocol);
  expectDrop(
      pad60(ethernet(boardMacOf(kId), kHostMac, 0x0800, ipv4(kHostIp, kBoardIp, 2, Bytes(8, 0)))),
      Drop::kIpProtocol);
}

TEST_F(NetTest, BadUdpHeadersChecksumsAndPortsAreDropped) {
  const Bytes req = quadRead(reqHeader(kId, 4));
  Bytes u = udp(kHostIp, kBoardIp, kHostPort, 1394, req);
  Bytes longer = u;
  longer[5] = static_cast<std::uint8_t>(longer[5] + 2);  // UDP length != total length - 20
  expectDrop(
      pad60(ethernet(boardMacOf(kId), kHostMac, 0x0800, ipv4(kHostIp, kBoardIp, 17, longer))),
      Drop::kUdpHeader);
  Bytes seven = u;
  seven[4] = 0;
  seven[5] = 7;
  expectDrop(pad60(ethernet(boardMacOf(kId), kHostMac, 0x0800, ipv4(kHostIp, kBoardIp, 17, seven))),
             Drop::kUdpHeader);
  // IP datagram with only 6 bytes of UDP.
  expectDrop(pad60(ethernet(boardMacOf(kId), kHostMac, 0x0800,
                            ipv4(kHostIp, kBoardIp, 17, Bytes(u.begin(), u.begin() + 6)))),
             Drop::kUdpHeader);
  Bytes bad = udp(kHostIp, kBoardIp, kHostPort, 1394, req, true);
  bad[7] = static_cast<std::uint8_t>(bad[7] ^ 0x01);
  expectDrop(pad60(ethernet(boardMacOf(kId), kHostMac, 0x0800, ipv4(kHostIp, kBoardIp, 17, bad))),
             Drop::kUdpChecksum);
  expectDrop(udpFrame(req, boardMacOf(kId), kBoardIp, 1395), Drop::kUdpPort);
  expectDrop(udpFrame(req, boardMacOf(kId), kBoardIp, 0x9405), Drop::kUdpPort);  // byte-swapped
  EXPECT_NE(core_.readRegister(12, ctxAt(cycle_)) & (1u << 26), 0u);
  // A correct non-zero checksum (pseudo-header included) and a zero checksum are both accepted.
  send(udpFrame(req, boardMacOf(kId), kBoardIp, 1394, true));
  EXPECT_TRUE(last_.replied);
  send(udpFrame(req, boardMacOf(kId), kBoardIp, 1394, false));
  EXPECT_TRUE(last_.replied);
}

TEST_F(NetTest, EthresSumsTheDropCountersAndAWriteClearsTheErrorBits) {
  expectDrop(Bytes(3, 0), Drop::kShort);
  expectDrop(udpFrame(quadRead(reqHeader(kId, 4)), boardMacOf(kId), kBoardIp, 7), Drop::kUdpPort);
  const std::uint32_t e = core_.readRegister(12, ctxAt(cycle_));
  EXPECT_EQ(e & 0xFFFF, 2u);
  EXPECT_EQ(e >> 31, 1u);               // FPGA V2
  EXPECT_NE(e & (1u << 29), 0u);        // init ok
  EXPECT_NE(e & (1u << 19), 0u);        // link
  EXPECT_EQ((e >> 25) & 0xF, 0b1010u);  // [28] length, [26] UDP
  qwrite(12, 0);
  const std::uint32_t e2 = core_.readRegister(12, ctxAt(cycle_));
  EXPECT_EQ((e2 >> 25) & 0xF, 0u);
  EXPECT_EQ(e2 & 0xFFFF, 2u);  // the counters stay
  model::CoreContext c = ctxAt(cycle_);
  c.eth_init_ok = false;
  c.eth_link = false;
  EXPECT_EQ(core_.readRegister(12, c) & ((1u << 29) | (1u << 19)), 0u);
}

TEST_F(NetTest, FramesReceivedAndSentAreCounted) {
  send(Bytes(2, 0));                         // dropped
  send(goodRead());                          // answered
  sendUdp(quadWrite(reqHeader(kId, 1), 5));  // applied
  EXPECT_EQ(core_.counter(0), 3);
  EXPECT_EQ(core_.counter(1), 1);
  // A read of counter 0 sees its own request, counter 1 not yet its own reply.
  EXPECT_EQ(qread(0x4100), 4u);
  EXPECT_EQ(qread(0x4101), 2u);
  EXPECT_EQ(core_.counter(1), 3);
}

TEST_F(NetTest, DropCountersSaturateAndExtraByte3WrapsModulo256) {
  for (int i = 0; i < 65540; ++i) core_.process(nullptr, 0, false, ctxAt(cycle_ + 10));
  EXPECT_EQ(core_.counter(static_cast<int>(Drop::kShort)), 0xFFFF);
  EXPECT_EQ(core_.counter(0), 0xFFFF);
  EXPECT_EQ(core_.readRegister(12, ctxAt(cycle_)) & 0xFFFF, 0xFFFFu);
  // 65540 dropped frames: 65540 mod 256 = 4 (counted with a bus-generation drop: 5 with itself).
  sendUdp(quadRead(reqHeader(kId, 4, 9, 0, 1)));
  ASSERT_TRUE(last_.replied);
  const std::size_t extra = last_.reply.size() - 8;
  EXPECT_EQ(last_.reply[extra + 3], 5);
}

TEST_F(NetTest, ArpRequestForOurIpGetsTheExactReply) {
  assignIp();
  send(arpRequest(kBoardIp));
  ASSERT_TRUE(last_.replied);
  EXPECT_EQ(last_.reply_total_time_offset, -1);
  const Mac ours = boardMacOf(kId);
  Bytes want;
  appendArr(want, kHostMac);
  appendArr(want, ours);
  append16(want, 0x0806);
  append16(want, 1);
  append16(want, 0x0800);
  want.push_back(6);
  want.push_back(4);
  append16(want, 2);
  appendArr(want, ours);
  appendArr(want, kBoardIp);
  appendArr(want, kHostMac);
  appendArr(want, kHostIp);
  EXPECT_EQ(last_.reply, want);
  EXPECT_EQ(last_.reply.size(), 42u);
  // Unicast to our MAC also works.
  send(arpRequest(kBoardIp, ours));
  EXPECT_EQ(last_.reply, want);
}

TEST_F(NetTest, ArpWhileUnassignedAdoptsTheTargetIp) {
  ASSERT_EQ(core_.ipAddress(), model::kIpUnassigned);
  const Ip other{10, 1, 2, 3};
  send(arpRequest(other));
  EXPECT_TRUE(last_.replied);
  EXPECT_EQ(core_.ipAddress(), ipReg(other));
  EXPECT_EQ(Bytes(last_.reply.begin() + 28, last_.reply.begin() + 32),
            Bytes(other.begin(), other.end()));
  // Once assigned, requests for other addresses are dropped.
  expectDrop(arpRequest(kBoardIp), Drop::kArp);
  EXPECT_EQ(core_.ipAddress(), ipReg(other));
}

TEST_F(NetTest, OtherArpFramesAreDropped) {
  assignIp();
  expectDrop(arpRequest(kBoardIp, kBroadcastMac, 2), Drop::kArp);  // a reply
  Bytes f = arpRequest(kBoardIp);
  f[15] = 6;  // htype 6
  expectDrop(f, Drop::kArp);
  f = arpRequest(kBoardIp);
  f[18] = 8;  // hlen
  expectDrop(f, Drop::kArp);
  f = arpRequest(kBoardIp);
  f.resize(41);
  expectDrop(f, Drop::kArp);
  f = arpRequest(kBoardIp);
  f.resize(42);  // exactly 42 is enough
  send(f);
  EXPECT_TRUE(last_.replied);
}

TEST_F(NetTest, IcmpEchoIsAnsweredWithSwappedAddressesAndAVerifyingChecksum) {
  assignIp();
  Bytes data;
  for (int i = 0; i < 37; ++i) data.push_back(static_cast<std::uint8_t>(i * 7 + 1));  // odd
  IpOpts o;
  o.id = 0xBEEF;
  o.flags_frag = 0;
  o.ttl = 99;
  const Bytes req = ethernet(boardMacOf(kId), kHostMac, 0x0800,
                             ipv4(kHostIp, kBoardIp, 1, icmp(8, 0, 0x4242, 17, data), o));
  send(req);
  ASSERT_TRUE(last_.replied);
  EXPECT_EQ(last_.drop, Drop::kNone);
  // Independent expectation: echo reply of the same data, header as docs/board.md section 5.
  const Bytes want = ethernet(kHostMac, boardMacOf(kId), 0x0800,
                              ipv4(kBoardIp, kHostIp, 1, icmp(0, 0, 0x4242, 17, data)));
  EXPECT_EQ(last_.reply, want);
  EXPECT_EQ(last_.reply.size(), req.size());
  // The ICMP checksum verifies (one's-complement sum of the message = 0xFFFF, i.e. checksum 0).
  EXPECT_EQ(inetChecksum(last_.reply, 34, last_.reply.size() - 34), 0);
  EXPECT_EQ(inetChecksum(last_.reply, 14, 20), 0);  // and the IP header's
  EXPECT_EQ(core_.counter(1), 1);
}

TEST_F(NetTest, IcmpEchoOf1472DataBytesIsAnswered) {
  assignIp();
  Bytes data(1472);
  for (std::size_t i = 0; i < data.size(); ++i) data[i] = static_cast<std::uint8_t>(i ^ 0x5A);
  send(ethernet(boardMacOf(kId), kHostMac, 0x0800,
                ipv4(kHostIp, kBoardIp, 1, icmp(8, 0, 0x0101, 0xFFFF, data))));
  ASSERT_TRUE(last_.replied);
  EXPECT_EQ(last_.reply, ethernet(kHostMac, boardMacOf(kId), 0x0800,
                                  ipv4(kBoardIp, kHostIp, 1, icmp(0, 0, 0x0101, 0xFFFF, data))));
  EXPECT_EQ(last_.reply.size(), 1514u);
}

TEST_F(NetTest, IcmpEchoFromAPaddedFrameKeepsTheDatagramLength) {
  assignIp();
  const Bytes req =
      pad60(ethernet(boardMacOf(kId), kHostMac, 0x0800,
                     ipv4(kHostIp, kBoardIp, 1, icmp(8, 0, 1, 2, Bytes{0xAA, 0xBB}))));
  send(req);
  ASSERT_TRUE(last_.replied);
  EXPECT_EQ(last_.reply.size(), 14u + 20u + 10u);
  EXPECT_EQ(inetChecksum(last_.reply, 34, 10), 0);
}

TEST_F(NetTest, BadOrShortOrNonEchoIcmpIsDropped) {
  assignIp();
  auto frame = [&](const Bytes& m) {
    return pad60(ethernet(boardMacOf(kId), kHostMac, 0x0800, ipv4(kHostIp, kBoardIp, 1, m)));
  };
  Bytes m = icmp(8, 0, 1, 1, Bytes(4, 1));
  m[9] = static_cast<std::uint8_t>(m[9] ^ 0x10);
  expectDrop(frame(m), Drop::kIcmp);                              // checksum
  expectDrop(frame(icmp(0, 0, 1, 1, Bytes(4, 1))), Drop::kIcmp);  // echo reply
  expectDrop(frame(icmp(13, 0, 1, 1, Bytes(4, 1))), Drop::kIcmp);
  expectDrop(frame(icmp(8, 1, 1, 1, Bytes(4, 1))), Drop::kIcmp);  // code 1
  Bytes seven = icmp(8, 0, 1, 1, {});
  seven.resize(7);
  expectDrop(frame(seven), Drop::kIcmp);
}

TEST_F(NetTest, FirstUnicastPacketWhileUnassignedAssignsTheIp) {
  ASSERT_EQ(core_.ipAddress(), model::kIpUnassigned);
  // A broadcast (last octet 255) does not assign, but is processed.
  const Ip bcast{169, 254, 255, 255};
  send(udpFrame(quadRead(reqHeader(kId, 4)), kBroadcastMac, bcast));
  EXPECT_TRUE(last_.replied);
  EXPECT_EQ(core_.ipAddress(), model::kIpUnassigned);
  // The reply's source IP is then 255.255.255.255.
  EXPECT_EQ(Bytes(last_.reply.begin() + 26, last_.reply.begin() + 30), Bytes(4, 0xFF));
  // A unicast packet assigns, even one that is dropped later (wrong port).
  send(udpFrame(quadRead(reqHeader(kId, 4)), boardMacOf(kId), kBoardIp, 4000));
  EXPECT_EQ(last_.drop, Drop::kUdpPort);
  EXPECT_EQ(core_.ipAddress(), ipReg(kBoardIp));
  // Once assigned, the destination is not checked: other addresses are answered, IP kept.
  const Ip other{10, 0, 0, 9};
  send(udpFrame(quadRead(reqHeader(kId, 4)), boardMacOf(kId), other));
  EXPECT_TRUE(last_.replied);
  EXPECT_EQ(core_.ipAddress(), ipReg(kBoardIp));
  EXPECT_EQ(Bytes(last_.reply.begin() + 26, last_.reply.begin() + 30),
            Bytes(kBoardIp.begin(), kBoardIp.end()));
  // A bad IP header does not assign.
  core_.reset(cycle_);
  IpOpts bad;
  bad.bad_checksum = true;
  send(pad60(
      ethernet(boardMacOf(kId), kHostMac, 0x0800,
               ipv4(kHostIp, kBoardIp, 17, udp(kHostIp, kBoardIp, 1, 1394, Bytes(18, 0)), bad))));
  EXPECT_EQ(core_.ipAddress(), model::kIpUnassigned);
}

TEST_F(NetTest, IpaddrWriteSetsTheIpEvenToUnassigned) {
  qwrite(11, 0x0A0B0C0Du);
  EXPECT_EQ(core_.ipAddress(), 0x0A0B0C0Du);
  EXPECT_EQ(qread(11), 0x0A0B0C0Du);
  qwrite(11, model::kIpUnassigned);
  EXPECT_EQ(core_.ipAddress(), model::kIpUnassigned);
}

TEST_F(NetTest, IcmpWhileUnassignedAssignsAndAnswers) {
  send(ethernet(boardMacOf(kId), kHostMac, 0x0800,
                ipv4(kHostIp, kBoardIp, 1, icmp(8, 0, 5, 6, Bytes(32, 0x61)))));
  EXPECT_TRUE(last_.replied);
  EXPECT_EQ(core_.ipAddress(), ipReg(kBoardIp));
}

TEST(BoardCoreNames, EveryDropHasItsName) {
  EXPECT_STREQ(model::dropName(Drop::kNone), "kNone");
  EXPECT_STREQ(model::dropName(Drop::kMacError), "kDropMacError");
  EXPECT_STREQ(model::dropName(Drop::kFwTooLong), "kDropFwTooLong");
  EXPECT_EQ(static_cast<int>(Drop::kFwTooLong), 21);
  EXPECT_EQ(static_cast<int>(Drop::kUdpPort), 14);
  EXPECT_STREQ(model::dropName(static_cast<Drop>(1)), "?");
}

TEST(BoardCoreConfig, BoardIdMustFitTheSwitch) {
  EXPECT_THROW(model::BoardCore(16), ConfigError);
  EXPECT_THROW(model::BoardCore(-1), ConfigError);
  EXPECT_NO_THROW(model::BoardCore(15));
}

}  // namespace
}  // namespace petmoco::test
