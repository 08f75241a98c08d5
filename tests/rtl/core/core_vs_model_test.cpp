// SPDX-License-Identifier: MIT
// The board core RTL against its frame-level reference model: every packet type and register,
// then a fuzz of random and mutated frames after each of which a valid read must be answered
// correctly and the counters must agree.
#include <gtest/gtest.h>

#include <cstdint>
#include <cstdlib>
#include <random>
#include <string>
#include <utility>
#include <vector>

#include "../enc/rtl_test_env.hpp"
#include "core_frames.hpp"
#include "core_harness.hpp"
#include "core_prom_cases.hpp"

namespace petmoco::test {
namespace {

constexpr int kBoard = 5;
using Mask = std::vector<std::pair<std::size_t, std::size_t>>;

/// Reply bytes of a quadlet or block read at `addr` (n quadlets) that hold RUN registers.
Mask runMask(std::size_t payload_at, bool block, std::uint16_t addr, std::size_t n) {
  Mask m;
  for (std::size_t i = 0; i < n; ++i) {
    if (freeRunning(static_cast<std::uint16_t>(addr + i))) {
      const std::size_t at = payload_at + (block ? 20 : 12) + 4 * i;
      m.push_back({at, at + 4});
    }
  }
  return m;
}

class CoreVsModel : public ::testing::Test {
 protected:
  CoreHarness h{2026, kBoard, 0x5A, 0x33, 0x00};
  Fw fw{kBoard, 0, 0, proto::kFwCtrlNoForward};

  std::uint8_t nextTl() { return fw.tl = static_cast<std::uint8_t>((fw.tl + 1) & 0x3F); }

  void readAndCompare(std::uint16_t addr, const char* what) {
    nextTl();
    h.send(viaUdp(kBoard, quadReadReq(fw, addr)));
    ASSERT_TRUE(settle(what, runMask(42, false, addr, 1)));
  }

  bool settle(const char* what, const Mask& mask = {}) {
    for (std::uint64_t n = 0; n < 400000; ++n) {
      h.tick();
      if (n >= 2 && h.rtl().idle()) break;
    }
    return h.compareReplies(what, mask);
  }

  /// Every register of the board (channel 0), every channel register, every counter.
  void compareAllRegisters(const char* what) {
    forEveryRegisterAddress([&](std::uint16_t a) { readAndCompare(a, what); });
  }
};

TEST_F(CoreVsModel, ArpPingAndIpAssignmentAgree) {
  h.send(simnet::padded(simnet::arpRequest(kHostMac, kHostIp, simnet::ip4(10, 0, 0, 7))));
  ASSERT_TRUE(settle("ARP while unassigned"));
  h.send(simnet::padded(simnet::arpRequest(kHostMac, kHostIp, simnet::ip4(10, 0, 0, 8))));
  ASSERT_TRUE(settle("ARP for another address"));
  for (std::size_t n : {0u, 1u, 2u, 3u, 17u, 56u, 100u, 1000u, 1472u - 8u}) {
    std::vector<std::uint8_t> data(n);
    for (std::size_t i = 0; i < n; ++i) data[i] = static_cast<std::uint8_t>(i * 31 + n);
    h.send(simnet::padded(simnet::pingFrame(simnet::boardMac(kBoard), kHostMac, kHostIp,
                                            simnet::ip4(10, 0, 0, 7), static_cast<std::uint16_t>(n),
                                            1, data)));
    ASSERT_TRUE(settle("ping"));
  }
  readAndCompare(11, "IPADDR after ARP");
}

TEST_F(CoreVsModel, EveryRegisterReadsTheSame) { compareAllRegisters("register dump after reset"); }

TEST_F(CoreVsModel, WritesThenEveryRegisterReadsTheSame) {
  const std::pair<std::uint16_t, std::uint32_t> writes[] = {
      {0, 0x000C0000},  {0, 0x00000F0F},  {0, 0x00030000},  {0, 0x00000A05},
      {1, 0x12345678},  {3, 0x0000},      {11, 0x0100A8C0}, {12, 0},
      {0x14, 0xFFFFFE}, {0x24, 0x000001}, {0x8C, 0x100},    {0x9C, 0x101},
      {0x1C, 0x1},      {0x15, 0xDEAD},   {7, 0x99},        {0x4100, 5}};
  for (const auto& w : writes) {
    nextTl();
    h.send(viaUdp(kBoard, quadWriteReq(fw, w.first, w.second)));
    ASSERT_TRUE(settle("quadlet write"));
  }
  compareAllRegisters("register dump after writes");
}

TEST_F(CoreVsModel, BlockReadsOfEveryLengthAgree) {
  for (std::size_t nq : {1u, 2u, 7u, 51u, 52u, 59u, 60u, 61u, 64u, 100u, 360u}) {
    nextTl();
    h.send(viaUdp(kBoard, blockReadReq(fw, 0, 4 * nq)));
    ASSERT_TRUE(settle("real-time block read")) << nq;
  }
  for (std::uint16_t addr : {std::uint16_t{0x0001}, std::uint16_t{0x0010}, std::uint16_t{0x0013},
                             std::uint16_t{0x00F8}, std::uint16_t{0x4100}, std::uint16_t{0x2000}}) {
    for (std::size_t nq : {1u, 16u, 40u}) {
      nextTl();
      h.send(viaUdp(kBoard, blockReadReq(fw, addr, 4 * nq)));
      ASSERT_TRUE(settle("register block read", runMask(42, true, addr, nq))) << addr << " " << nq;
    }
  }
  // Too long: an extra-data-only reply.
  nextTl();
  h.send(viaUdp(kBoard, blockReadReq(fw, 0x10, 1444)));
  ASSERT_TRUE(settle("too-long block read"));
}

TEST_F(CoreVsModel, BlockAndRealTimeWritesAgree) {
  nextTl();
  h.send(viaUdp(kBoard, blockWriteReq(fw, 0x14, {0x111111, 0x0, 0x0, 0x0})));
  ASSERT_TRUE(settle("block write"));
  // Unicast real-time write: 8 DAC quadlets (none valid) and the control quadlet: power on.
  std::vector<std::uint32_t> rt(9, 0);
  rt[8] = 0x000C0000;
  nextTl();
  h.send(viaUdp(kBoard, blockWriteReq(fw, 0, rt)));
  ASSERT_TRUE(settle("real-time write"));
  // Broadcast: two groups, the second one ours, with valid DAC quadlets and control 0 (no write).
  std::vector<std::uint32_t> bc(18, 0);
  bc[0] = 0x80000000u | (2u << 24);
  bc[9] = 0x80000000u | (static_cast<std::uint32_t>(kBoard) << 24);
  bc[17] = 0x00030000;  // relay on
  Fw b = fw;
  b.node = 0x3F;
  nextTl();
  h.send(viaUdp(kBoard, blockWriteReq(b, 0, bc)));
  ASSERT_TRUE(settle("broadcast real-time write"));
  compareAllRegisters("register dump after block writes");
}

// The broadcast read (Rev 7 hub): queries to node 0x3F with masks that hold our board first, after
// lower boards, or not at all; hub block reads as the stock host sends them (29 N + 1 quadlets)
// and longer; the query register; a real-time read in between (it takes a new sample too).
TEST_F(CoreVsModel, BroadcastQueryAndHubReadsAgree) {
  Fw bc = fw;
  bc.node = 0x3F;
  const std::uint32_t ours = 1u << kBoard;
  const std::uint32_t masks[] = {ours, ours | 0x1u, ours | 0x7u | 0x8000u, 0x1u, 0xFFFFu, 0u};
  std::uint32_t seq = 1;
  for (std::uint32_t mask : masks) {
    for (int rep = 0; rep < 2; ++rep) {
      nextTl();
      h.send(viaUdp(kBoard, quadWriteReq(bc, 0x1800, seq++ << 16 | mask)));
      ASSERT_TRUE(settle("broadcast query"));
      for (int k = 0; k < 200 * rep; ++k) h.tick();  // the sample stays what the query took
      int n = 0;
      for (int b = 0; b < 16; ++b) n += static_cast<int>((mask >> b) & 1u);
      for (std::size_t nq : {static_cast<std::size_t>(29 * n + 1), std::size_t{100}}) {
        nextTl();
        h.send(viaUdp(kBoard, blockReadReq(fw, 0x1000, 4 * nq)));
        ASSERT_TRUE(settle("hub block read")) << std::hex << mask << " " << std::dec << nq;
      }
      readAndCompare(0x1800, "query register");
      readAndCompare(0x1803, "hub register 0x1803");
    }
  }
  nextTl();
  h.send(viaUdp(kBoard, blockReadReq(fw, 0, 4 * 60)));
  ASSERT_TRUE(settle("real-time read after the queries"));
  nextTl();
  h.send(viaUdp(kBoard, quadWriteReq(bc, 0x1800, 0x00070000u | (1u << kBoard))));
  ASSERT_TRUE(settle("broadcast query"));
  nextTl();
  h.send(viaUdp(kBoard, blockReadReq(fw, 0, 4 * 60)));
  ASSERT_TRUE(settle("real-time read: the sample since the query"));
  nextTl();
  h.send(viaUdp(kBoard, blockReadReq(fw, 0x1000, 4 * 30)));
  ASSERT_TRUE(settle("hub read after a real-time read: its sample"));
}

// The PROM interface (prom_if in the core, model::PromIf beside the frame-level model):
// core_prom_cases.hpp.
TEST_F(CoreVsModel, PromCommandsAndBlockWritesAgree) {
  promCommandsAndBlockWritesAgree(h, fw, kBoard);
}

TEST_F(CoreVsModel, RawEthernetBusGenerationAndNodeRulesAgree) {
  nextTl();
  h.send(viaRaw(kBoard, quadReadReq(fw, 4)));
  ASSERT_TRUE(settle("raw quadlet read"));
  nextTl();
  h.send(viaRaw(kBoard, blockReadReq(fw, 0, 208)));
  ASSERT_TRUE(settle("raw block read"));
  Fw g = fw;
  g.gen = 3;
  h.send(viaUdp(kBoard, quadReadReq(g, 4)));
  ASSERT_TRUE(settle("wrong bus generation"));
  g.node = 0x3F;
  h.send(viaUdp(kBoard, quadReadReq(g, 4)));
  ASSERT_TRUE(settle("wrong bus generation, broadcast"));
  Fw other = fw;
  other.node = 2;
  h.send(viaUdp(kBoard, quadReadReq(other, 4)));
  ASSERT_TRUE(settle("another node"));
  compareAllRegisters("counters after the node rules");
}

std::uint64_t fuzzFrames() { return test::envCount("PETMOCO_FUZZ_FRAMES", 100000); }

TEST_F(CoreVsModel, FuzzedFramesNeverWedgeTheCoreAndCountersAgree) {
  // The watchdog is switched off first: its bit in STATUS moves by itself (docs/board.md §8).
  nextTl();
  h.send(viaUdp(kBoard, quadWriteReq(fw, 3, 0)));
  ASSERT_TRUE(settle("TIMEOUT = 0"));
  h.setGaps(0.05);
  h.setBackPressure(0.2);
  std::mt19937_64 rng(0xF022);
  const std::uint64_t n = fuzzFrames();
  std::uint64_t replies_checked = 0;
  for (std::uint64_t i = 0; i < n; ++i) {
    bool bad = false;
    auto f = fuzzFrame(rng, kBoard, fw, bad);
    h.send(f, bad);
    // The follow-up: a valid quadlet read of a register that does not move by itself.
    static constexpr std::uint16_t kProbe[] = {0,    4,    7,      11,     12,    0x15,
                                               0x14, 0x1C, 0x4100, 0x4102, 0x410E};
    const std::uint16_t probe = kProbe[rng() % (sizeof kProbe / sizeof kProbe[0])];
    nextTl();
    // A quarter of the probes come by raw Ethernet (ETHRES [20] tells the two apart).
    h.send(rng() % 4 == 0 ? viaRaw(kBoard, quadReadReq(fw, probe))
                          : viaUdp(kBoard, quadReadReq(fw, probe)));
    const bool ok = settle("fuzz frame and probe", {});
    if (!ok) {
      std::string hexdump;
      for (auto v : f) {
        char buf[4];
        std::snprintf(buf, sizeof buf, "%02x", v);
        hexdump += buf;
      }
      ADD_FAILURE() << "at fuzz frame " << i << " (" << f.size() << " bytes, bad " << bad
                    << "): " << hexdump;
      return;
    }
    replies_checked += 1;
    if (i % 20000 == 19999) compareAllRegisters("register dump during the fuzz");
  }
  compareAllRegisters("register dump after the fuzz");
  // Every drop class the fuzz should reach was reached (counters read from the model, which
  // the RTL matched above).
  for (int k : {3, 5, 6, 9, 13, 14, 15, 16, 17, 18, 19, 20}) {
    EXPECT_GT(h.core().counter(k), 0u) << model::dropName(static_cast<model::Drop>(k));
  }
  std::printf("fuzz: %llu frames, %llu probes answered; received %u, sent %u\n",
              static_cast<unsigned long long>(n), static_cast<unsigned long long>(replies_checked),
              h.core().counter(0), h.core().counter(1));
}

}  // namespace
}  // namespace petmoco::test

namespace petmoco::test {
namespace {

std::vector<std::uint8_t> fromHex(const char* hex) {
  std::vector<std::uint8_t> v;
  for (const char* p = hex; p[0] && p[1]; p += 2) {
    v.push_back(static_cast<std::uint8_t>(std::stoi(std::string(p, 2), nullptr, 16)));
  }
  return v;
}

// Found by the fuzz: a raw real-time read in a frame cut to 50 bytes. (What it found was the
// total-time field torn across 255 -> 256 between its two bytes; any such read covers it.)
TEST_F(CoreVsModel, RawRealTimeReadInATruncatedFrameAgrees) {
  h.setGaps(0.05);
  h.setBackPressure(0.2);
  for (int k = 0; k < 3; ++k) {
    h.send(
        fromHex("fa610e13940502000000000100160100ffc57450ffd0000000000000008000006d80f578"
                "0000000000000000000000000000"));
    ASSERT_TRUE(settle("raw real-time read, truncated frame")) << k;
  }
}

}  // namespace
}  // namespace petmoco::test
