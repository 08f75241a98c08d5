// SPDX-License-Identifier: MIT
// The board top with the portable core, through the KSZ8851 pins: ARP, ICMP echo, quadlet read of
// VERSION, the 60-quadlet real-time block read, ETHRES and a frame the chip marks bad. Requests
// are built by hand from docs/board.md / docs/protocol.md (1394 payloads with the proto codec);
// expected replies come from those tables.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdint>
#include <cstdio>
#include <string>
#include <vector>

#include "board_bench.hpp"
#include "petmoco/proto/packet.hpp"

namespace petmoco::test {
namespace {

constexpr std::uint8_t kBoardId = 5;
constexpr std::uint32_t kHostIp = 0xA9FE0001;   // 169.254.0.1
constexpr std::uint32_t kBoardIp = 0xA9FE0064;  // 169.254.0.100
constexpr std::uint16_t kHostPort = 40000;

void expectNoViolations(const ksz8851::Ksz8851Bfm& chip) {
  for (const auto& v : chip.violations()) ADD_FAILURE() << "cycle " << v.cycle << ": " << v.what;
}

void putMac(Bytes& b, const Mac& m) {
  for (std::uint8_t x : m) b.push_back(x);
}

Bytes arpRequest(std::uint32_t target_ip) {
  Bytes f = ethHeader(kBroadcastMac, kHostMac, 0x0806);
  put16(f, 1);
  put16(f, 0x0800);
  f.push_back(6);
  f.push_back(4);
  put16(f, 1);
  putMac(f, kHostMac);
  put32(f, kHostIp);
  putMac(f, Mac{});
  put32(f, target_ip);
  return f;
}

Bytes udpRequest(const std::uint8_t* payload, std::size_t n) {
  const Bytes seg = udp(kHostPort, 1394, Bytes(payload, payload + n));
  return concat(ethHeader(boardMac(kBoardId), kHostMac, 0x0800), ipv4(17, kHostIp, kBoardIp, seg));
}

/// The UDP payload of a reply frame (the IP total length bounds it: the chip pads short frames).
Bytes udpPayload(const Bytes& f) {
  const std::size_t total = get16(f, 16);
  return Bytes(f.begin() + 42, f.begin() + 14 + static_cast<std::ptrdiff_t>(total));
}

class BoardProtocol : public ::testing::Test {
 protected:
  void SetUp() override {
    ASSERT_TRUE(bench_.runUntil([&] { return bench_.initOk(); }, bench_.initBudget()));
    // The first ARP request gives the board its IP (docs/board.md section 3).
    bench_.chip().receiveFrame(arpRequest(kBoardIp));
    arp_reply_ = bench_.awaitSent(20000);
  }
  void TearDown() override { expectNoViolations(bench_.chip()); }

  /// Sends a 1394 request over UDP and returns the reply frame (empty if none).
  Bytes exchange(const std::uint8_t* payload, std::size_t n, std::uint16_t status = 0) {
    bench_.chip().receiveFrame(udpRequest(payload, n), status);
    return bench_.awaitSent(30000);
  }

  /// Checks the Ethernet/IPv4/UDP framing of a reply and decodes its 1394 payload.
  proto::Reply decode(const Bytes& f, Bytes& payload_storage) {
    proto::Reply r;
    EXPECT_GE(f.size(), 42u);
    if (f.size() < 42) return r;
    EXPECT_EQ(Bytes(f.begin(), f.begin() + 6), Bytes(kHostMac.begin(), kHostMac.end()));
    const Mac ours = boardMac(kBoardId);
    EXPECT_EQ(Bytes(f.begin() + 6, f.begin() + 12), Bytes(ours.begin(), ours.end()));
    EXPECT_EQ(get16(f, 12), 0x0800);
    EXPECT_EQ(f[14], 0x45);
    EXPECT_EQ(f[23], 17);
    EXPECT_EQ(onesSum(f, 14, 20), 0xFFFF) << "IP header checksum";
    EXPECT_EQ(get32(f, 26), kBoardIp);
    EXPECT_EQ(get32(f, 30), kHostIp);
    EXPECT_EQ(get16(f, 34), 1394);
    EXPECT_EQ(get16(f, 36), kHostPort);
    const std::size_t udp_len = get16(f, 38);
    const std::uint32_t pseudo = (kBoardIp >> 16) + (kBoardIp & 0xFFFF) + (kHostIp >> 16) +
                                 (kHostIp & 0xFFFF) + 17 + static_cast<std::uint32_t>(udp_len);
    if (get16(f, 40) != 0) {
      EXPECT_EQ(onesSum(f, 34, udp_len, pseudo), 0xFFFF) << "UDP checksum (chip offload)";
    }
    payload_storage = udpPayload(f);
    EXPECT_EQ(proto::decodeReply(payload_storage.data(), payload_storage.size(), r),
              proto::CodecError::kOk);
    return r;
  }

  std::uint32_t readQuadlet(std::uint16_t addr, std::uint8_t tl) {
    std::uint8_t buf[64];
    proto::RequestHeader h;
    h.fw_flags = proto::kFwCtrlNoForward;
    h.node = kBoardId;
    h.tl = tl;
    h.address = addr;
    const auto e = proto::encodeQuadRead(buf, sizeof buf, h);
    Bytes storage;
    const proto::Reply r = decode(exchange(buf, e.size), storage);
    EXPECT_EQ(r.kind, proto::ReplyKind::kQuadlet);
    EXPECT_EQ(r.header.tl, tl);
    return r.quadlet;
  }

  BoardBench bench_{21, kBoardId};
  Bytes arp_reply_;
};

TEST_F(BoardProtocol, ArpRequestForItsIpGetsTheReplyOfTheSpec) {
  // 42 bytes (section 3), padded by the chip to 60 with zeros.
  Bytes expected = ethHeader(kHostMac, boardMac(kBoardId), 0x0806);
  put16(expected, 1);
  put16(expected, 0x0800);
  expected.push_back(6);
  expected.push_back(4);
  put16(expected, 2);
  putMac(expected, boardMac(kBoardId));
  put32(expected, kBoardIp);
  putMac(expected, kHostMac);
  put32(expected, kHostIp);
  expected.resize(60, 0);
  EXPECT_EQ(arp_reply_, expected);
}

TEST_F(BoardProtocol, IcmpEchoRequestGetsAnEchoReply) {
  Bytes icmp{8, 0, 0, 0};
  put16(icmp, 0x1234);
  put16(icmp, 7);
  for (int i = 0; i < 56; ++i) icmp.push_back(static_cast<std::uint8_t>(i + 0x20));
  const std::uint16_t c = static_cast<std::uint16_t>(~onesSum(icmp, 0, icmp.size()));
  icmp[2] = static_cast<std::uint8_t>(c >> 8);
  icmp[3] = static_cast<std::uint8_t>(c);
  bench_.chip().receiveFrame(
      concat(ethHeader(boardMac(kBoardId), kHostMac, 0x0800), ipv4(1, kHostIp, kBoardIp, icmp)));
  const Bytes f = bench_.awaitSent(30000);
  ASSERT_EQ(f.size(), 14u + 20u + icmp.size());
  EXPECT_EQ(Bytes(f.begin(), f.begin() + 6), Bytes(kHostMac.begin(), kHostMac.end()));
  EXPECT_EQ(get16(f, 12), 0x0800);
  EXPECT_EQ(f[14], 0x45);
  EXPECT_EQ(get16(f, 16), 20 + icmp.size());
  EXPECT_EQ(f[23], 1);
  EXPECT_EQ(onesSum(f, 14, 20), 0xFFFF);
  EXPECT_EQ(get32(f, 26), kBoardIp);
  EXPECT_EQ(get32(f, 30), kHostIp);
  EXPECT_EQ(f[34], 0);  // echo reply
  EXPECT_EQ(f[35], 0);
  EXPECT_EQ(onesSum(f, 34, icmp.size()), 0xFFFF) << "ICMP checksum";
  EXPECT_EQ(Bytes(f.begin() + 38, f.end()), Bytes(icmp.begin() + 4, icmp.end()));
}

/// An ICMP echo request frame with `data_len` data bytes (frame length 42 + data_len).
Bytes icmpEcho(std::size_t data_len, std::uint16_t seq) {
  Bytes icmp{8, 0, 0, 0};
  put16(icmp, 0x4242);
  put16(icmp, seq);
  for (std::size_t i = 0; i < data_len; ++i) {
    icmp.push_back(static_cast<std::uint8_t>(i * 13 + seq));
  }
  const std::uint16_t c = static_cast<std::uint16_t>(~onesSum(icmp, 0, icmp.size()));
  icmp[2] = static_cast<std::uint8_t>(c >> 8);
  icmp[3] = static_cast<std::uint8_t>(c);
  return concat(ethHeader(boardMac(kBoardId), kHostMac, 0x0800), ipv4(1, kHostIp, kBoardIp, icmp));
}

/// The reply must carry the request's ICMP data and sequence number.
void expectEchoOf(const Bytes& reply, const Bytes& request) {
  ASSERT_EQ(reply.size(), std::max<std::size_t>(request.size(), 60))
      << "request " << request.size();
  EXPECT_EQ(reply[34], 0);
  EXPECT_EQ(get16(reply, 40), get16(request, 40));
  EXPECT_EQ(Bytes(reply.begin() + 42, reply.begin() + static_cast<std::ptrdiff_t>(request.size())),
            Bytes(request.begin() + 42, request.end()));
}

TEST_F(BoardProtocol, EchoFramesOfEveryLengthModuloFourPassWholeBothWays) {
  // Frame lengths 42..1514: every byte-count residue mod 4 through the chip's FIFOs.
  std::uint16_t seq = 0;
  for (std::size_t data : {0, 1, 2, 3, 17, 18, 19, 20, 200, 201, 1000, 1471, 1472}) {
    const Bytes req = icmpEcho(data, ++seq);
    bench_.chip().receiveFrame(req);
    expectEchoOf(bench_.awaitSent(20 * req.size() + 10000), req);
  }
}

TEST_F(BoardProtocol, BackToBackFramesInTheChipQueueAreAllAnsweredInOrder) {
  std::vector<Bytes> reqs;
  for (std::uint16_t k = 0; k < 6; ++k) reqs.push_back(icmpEcho(30 + 41 * k, k));
  for (const auto& r : reqs) bench_.chip().receiveFrame(r);
  for (const auto& r : reqs) expectEchoOf(bench_.awaitSent(40000), r);
  EXPECT_EQ(bench_.chip().rxQueued(), 0u);
}

TEST_F(BoardProtocol, FramesArrivingWhileTheBoardRepliesAreNotLost) {
  std::vector<Bytes> reqs;
  for (std::uint16_t k = 0; k < 20; ++k) reqs.push_back(icmpEcho(20 + 60 * (k % 7), k));
  std::vector<Bytes> sent;
  std::size_t next = 0;
  for (std::uint64_t c = 0; c < 400000 && sent.size() < reqs.size(); ++c) {
    if (next < reqs.size() && c % 700 == 0) bench_.chip().receiveFrame(reqs[next++]);
    bench_.tick();
    while (!bench_.chip().sentFrames().empty()) {
      sent.push_back(std::move(bench_.chip().sentFrames().front()));
      bench_.chip().sentFrames().pop_front();
    }
  }
  ASSERT_EQ(sent.size(), reqs.size());
  for (std::size_t k = 0; k < reqs.size(); ++k) expectEchoOf(sent[k], reqs[k]);
}

TEST_F(BoardProtocol, ChipFiltersFramesForOtherBoardsWithTheMacTheDriverSet) {
  Bytes req = icmpEcho(10, 1);
  req[5] = kBoardId + 1;  // FA:61:0E:13:94:06: another board
  bench_.chip().receiveFrame(req);
  bench_.run(10000);
  EXPECT_TRUE(bench_.chip().sentFrames().empty());
  EXPECT_EQ(bench_.chip().rxDropped(), 1u);
}

/// Where the cycles of one request/reply go: the driver's receive (arrival at the chip until the
/// chip has dequeued the frame), the core (until the driver's first TX FIFO write), and the
/// driver's transmit (until the chip sends the frame).
struct Phases {
  std::uint64_t rx = 0, core = 0, tx = 0;
};

Phases measure(BoardBench& bench, const Bytes& frame) {
  Phases p;
  bench.chip().receiveFrame(frame);
  std::uint64_t t = bench.cycles();
  bench.runUntil([&] { return bench.chip().rxQueued() == 0; }, 100000);
  p.rx = bench.cycles() - t;
  t = bench.cycles();
  const std::uint64_t writes = bench.chip().dataWrites();
  bench.runUntil([&] { return bench.chip().dataWrites() != writes; }, 100000);
  p.core = bench.cycles() - t;
  t = bench.cycles();
  bench.runUntil([&] { return !bench.chip().sentFrames().empty(); }, 100000);
  p.tx = bench.cycles() - t;
  bench.chip().sentFrames().clear();
  return p;
}

TEST_F(BoardProtocol, DriverReceiveAndTransmitStayWithinTheAccessBudget) {
  // docs/board_top.md: a register access costs 12 cycles, a data word 7 (5 on the bus, 1 to
  // start, 1 to see it done; RX words are read ahead while the previous word's bytes go out).
  // Receive: 8 register accesses + 3 header words + ceil4(len+4)/2 words, after the 2-cycle IRQ
  // synchronizer and up to 16 cycles of state changes. Transmit, from its first FIFO write: 2 +
  // ceil4(len)/2 words + 3 registers.
  for (std::size_t data : {18, 1472}) {
    const Bytes req = icmpEcho(data, static_cast<std::uint16_t>(data));
    const std::size_t len = req.size();
    const std::uint64_t rx_budget = 2 + 16 + 8 * 12 + 3 * 7 + (len + 4 + 3) / 4 * 2 * 7;
    const std::uint64_t tx_budget = (2 + (len + 3) / 4 * 2) * 7 + 3 * 12 + 4;
    const Phases p = measure(bench_, req);
    std::printf(
        "%zu-byte frame: driver rx %llu (budget %llu), core %llu, driver tx %llu (budget "
        "%llu) sysclk cycles\n",
        len, static_cast<unsigned long long>(p.rx), static_cast<unsigned long long>(rx_budget),
        static_cast<unsigned long long>(p.core), static_cast<unsigned long long>(p.tx),
        static_cast<unsigned long long>(tx_budget));
    EXPECT_LE(p.rx, rx_budget) << "frame of " << len << " bytes";
    EXPECT_LE(p.tx, tx_budget) << "frame of " << len << " bytes";
  }
}

TEST_F(BoardProtocol, InvalidFrameIsReleasedUnreadAndTheNextOneAnswered) {
  const Bytes bad = icmpEcho(30, 1);
  const Bytes good = icmpEcho(31, 2);
  bench_.chip().receiveInvalidFrame(bad);
  bench_.chip().receiveFrame(good);
  expectEchoOf(bench_.awaitSent(30000), good);
  EXPECT_EQ(bench_.chip().rxReleased(), 1u);
  EXPECT_TRUE(bench_.chip().sentFrames().empty());
}

TEST_F(BoardProtocol, DriverWaitsForTxMemoryWhileTheChipCannotSend) {
  // Eight 1042-byte replies do not fit the 6 KB TX memory: the driver must wait on TXMIR (the
  // BFM flags a frame written over the free memory) and send the rest once the chip drains.
  bench_.chip().setTxPaused(true);
  std::vector<Bytes> reqs;
  for (std::uint16_t k = 0; k < 8; ++k) reqs.push_back(icmpEcho(1000, k));
  for (const auto& r : reqs) bench_.chip().receiveFrame(r);
  bench_.run(150000);
  EXPECT_TRUE(bench_.chip().sentFrames().empty());
  EXPECT_LT(bench_.chip().reg(ksz8851::reg::kTxmir), 1042 + 4);  // memory full: driver waits
  bench_.chip().setTxPaused(false);
  for (const auto& r : reqs) expectEchoOf(bench_.awaitSent(100000), r);
  EXPECT_EQ(bench_.chip().rxQueued(), 0u);
}

TEST_F(BoardProtocol, QuadletReadOfVersionIsDqla) {
  EXPECT_EQ(readQuadlet(4, 9), 0x44514C41u);  // "DQLA"
}

TEST_F(BoardProtocol, EthresShowsTheDriversInitAndLink) {
  const std::uint32_t ethres = readQuadlet(12, 10);
  EXPECT_EQ(ethres >> 31, 1u);         // FPGA V2
  EXPECT_EQ((ethres >> 29) & 1u, 1u);  // eth_init_ok_i from ksz8851_if
  EXPECT_EQ((ethres >> 19) & 1u, 1u);  // eth_link_i
}

TEST_F(BoardProtocol, RealTimeBlockReadOf60QuadletsHasTheBoardLayout) {
  std::uint8_t buf[64];
  proto::RequestHeader h;
  h.fw_flags = proto::kFwCtrlNoForward;
  h.node = kBoardId;
  h.tl = 11;
  h.address = 0;
  const auto e = proto::encodeBlockRead(buf, sizeof buf, h, 240);
  Bytes storage;
  const Bytes f = exchange(buf, e.size);
  const proto::Reply r = decode(f, storage);
  ASSERT_EQ(r.kind, proto::ReplyKind::kBlock);
  ASSERT_EQ(r.length, 240);
  EXPECT_EQ(r.header.tl, 11);
  const Bytes data(r.data, r.data + 240);
  const std::uint32_t status = get32(data, 4);
  EXPECT_EQ(status >> 28, 8u);
  EXPECT_EQ((status >> 24) & 0xFu, kBoardId);
  EXPECT_EQ(get32(data, 12), 0u);  // no temperature sensor
  for (int q = 4; q < 12; ++q) EXPECT_EQ(get32(data, 4 * q), 0u) << "ADC quadlet " << q;
}

TEST_F(BoardProtocol, FrameTheChipMarksBadIsCountedAsMacErrorAndNotAnswered) {
  std::uint8_t buf[64];
  proto::RequestHeader h;
  h.fw_flags = proto::kFwCtrlNoForward;
  h.node = kBoardId;
  h.tl = 12;
  h.address = 4;
  const auto e = proto::encodeQuadRead(buf, sizeof buf, h);
  EXPECT_TRUE(exchange(buf, e.size, ksz8851::bits::kRxfhsrCrcError).empty());
  EXPECT_EQ(readQuadlet(0x4102, 13), 1u);  // kDropMacError counter
}

}  // namespace
}  // namespace petmoco::test
