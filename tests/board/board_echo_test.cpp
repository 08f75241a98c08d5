// SPDX-License-Identifier: MIT
// Board top with the echo stand-in core (tests/board/stand_in): frames go through the chip's RX
// FIFO, the driver's byte stream, the core, the driver's TX buffer and the chip's TX FIFO, and
// come back with the MACs swapped. Built while rtl/board.f names the stand-in.
#include <gtest/gtest.h>

#include <cstdint>
#include <random>
#include <vector>

#include "board_bench.hpp"

namespace petmoco::test {
namespace {

constexpr std::uint8_t kBoardId = 5;

void expectNoViolations(const ksz8851::Ksz8851Bfm& chip) {
  for (const auto& v : chip.violations()) ADD_FAILURE() << "cycle " << v.cycle << ": " << v.what;
}

Bytes frameOfLength(std::size_t n, std::uint32_t seed) {
  Bytes f = ethHeader(boardMac(kBoardId), kHostMac, static_cast<std::uint16_t>(n - 14));
  std::mt19937 rng(seed);
  while (f.size() < n) f.push_back(static_cast<std::uint8_t>(rng()));
  return f;
}

/// What the echo core sends back for `f`, after the chip's padding to 60 bytes.
Bytes expectedEcho(const Bytes& f) {
  Bytes e = ethHeader(kHostMac, boardMac(kBoardId), get16(f, 12));
  e.insert(e.end(), f.begin() + 14, f.end());
  if (e.size() < 60) e.resize(60, 0);
  return e;
}

class BoardEcho : public ::testing::Test {
 protected:
  void SetUp() override {
    ASSERT_TRUE(bench_.runUntil([&] { return bench_.initOk(); }, BoardBench::kInitBudget));
  }
  void TearDown() override { expectNoViolations(bench_.chip()); }
  BoardBench bench_{11, kBoardId};
};

TEST_F(BoardEcho, FramesOfEveryLengthModuloFourComeBackWhole) {
  for (std::size_t n : {14, 15, 16, 17, 42, 59, 60, 61, 62, 63, 64, 255, 1000, 1514}) {
    const Bytes f = frameOfLength(n, static_cast<std::uint32_t>(n));
    bench_.chip().receiveFrame(f);
    const Bytes sent = bench_.awaitSent(20 * n + 5000);
    EXPECT_EQ(sent, expectedEcho(f)) << "length " << n;
  }
  EXPECT_EQ(bench_.chip().rxQueued(), 0u);
}

TEST_F(BoardEcho, BackToBackFramesAreDrainedAndAnsweredInOrder) {
  std::vector<Bytes> frames;
  for (int k = 0; k < 6; ++k) frames.push_back(frameOfLength(60 + 37 * k, 100 + k));
  for (const auto& f : frames) bench_.chip().receiveFrame(f);
  for (const auto& f : frames) EXPECT_EQ(bench_.awaitSent(40000), expectedEcho(f));
  EXPECT_TRUE(bench_.chip().sentFrames().empty());
}

TEST_F(BoardEcho, FramesArrivingWhileReplyingAreNotLost) {
  std::vector<Bytes> frames;
  for (int k = 0; k < 20; ++k) frames.push_back(frameOfLength(64 + 50 * (k % 7), 200 + k));
  std::size_t next = 0;
  std::vector<Bytes> sent;
  for (std::uint64_t c = 0; c < 400000 && sent.size() < frames.size(); ++c) {
    if (next < frames.size() && c % 900 == 0) bench_.chip().receiveFrame(frames[next++]);
    bench_.tick();
    while (!bench_.chip().sentFrames().empty()) {
      sent.push_back(std::move(bench_.chip().sentFrames().front()));
      bench_.chip().sentFrames().pop_front();
    }
  }
  ASSERT_EQ(sent.size(), frames.size());
  for (std::size_t k = 0; k < frames.size(); ++k) EXPECT_EQ(sent[k], expectedEcho(frames[k]));
}

TEST_F(BoardEcho, FrameTheChipMarksBadReachesTheCoreWithTuser) {
  // The stand-in core drops a frame whose tlast carries tuser; the next good frame is answered.
  const Bytes bad = frameOfLength(80, 1);
  const Bytes good = frameOfLength(81, 2);
  bench_.chip().receiveFrame(bad, ksz8851::bits::kRxfhsrCrcError);
  bench_.chip().receiveFrame(good);
  EXPECT_EQ(bench_.awaitSent(20000), expectedEcho(good));
  bench_.run(5000);
  EXPECT_TRUE(bench_.chip().sentFrames().empty());
}

TEST_F(BoardEcho, ChipFiltersOtherUnicastMacsWithTheMacTheDriverSet) {
  Bytes other = frameOfLength(64, 3);
  other[5] = kBoardId + 1;  // FA:61:0E:13:94:06: another board
  bench_.chip().receiveFrame(other);
  bench_.run(5000);
  EXPECT_TRUE(bench_.chip().sentFrames().empty());
  EXPECT_EQ(bench_.chip().rxDropped(), 1u);
}

TEST_F(BoardEcho, ChipFillsIpAndUdpChecksumsOfSentFrames) {
  // An IPv4/UDP frame with both checksums 0 comes back with both valid (TXCR offload bits).
  Bytes payload(30);
  for (std::size_t i = 0; i < payload.size(); ++i) payload[i] = static_cast<std::uint8_t>(i * 7);
  const std::uint32_t src = 0xC0A80A02, dst = 0xC0A80A05;
  const Bytes seg = udp(50000, 1394, payload);
  const Bytes f =
      concat(ethHeader(boardMac(kBoardId), kHostMac, 0x0800), ipv4(17, src, dst, seg, false));
  bench_.chip().receiveFrame(f);
  const Bytes sent = bench_.awaitSent(20000);
  ASSERT_EQ(sent.size(), f.size());
  EXPECT_EQ(onesSum(sent, 14, 20), 0xFFFF) << "IP header checksum";
  const std::uint32_t pseudo = (src >> 16) + (src & 0xFFFF) + (dst >> 16) + (dst & 0xFFFF) + 17 +
                               static_cast<std::uint32_t>(seg.size());
  EXPECT_NE(get16(sent, 40), 0);
  EXPECT_EQ(onesSum(sent, 34, seg.size(), pseudo), 0xFFFF) << "UDP checksum";
}

}  // namespace
}  // namespace petmoco::test
