// SPDX-License-Identifier: MIT
// The PROM interface RTL (rtl/prom/prom_if.v) against its C++ reference model, every output every
// cycle, on randomized and ugly stimulus; and the stock host's programming sequence through the RTL
// into the M25P16 model (ID, sector erase, page program by block write, status polling, read back).
#include <gtest/gtest.h>

#include <cstdint>
#include <random>
#include <string>
#include <vector>

#include "../enc/rtl_test_env.hpp"
#include "Vprom_if.h"
#include "Vprom_if___024root.h"
#include "petmoco/m25p16/m25p16.hpp"
#include "petmoco/model/prom_if.hpp"
#include "petmoco/rtl/rtl_sim.hpp"

namespace petmoco::test {
namespace {

using Sim = rtl::RtlSim<Vprom_if>;
constexpr std::uint64_t kCyclePs = 20'345;  // 49.152 MHz

/// Verilated prom_if and the model side by side, with an M25P16 model (or random MISO) on the pins.
class Pair {
 public:
  explicit Pair(std::uint32_t seed, m25p16::Timing timing = {}) : sim_(seed), flash_(timing) {
    model::PromIfInputs in;
    in.rst = true;
    step(in);
    in.rst = false;
  }

  /// One cycle: both see `in` (miso from the flash unless `random_miso`); then compare.
  void step(model::PromIfInputs in, bool use_flash = true) {
    if (use_flash) in.miso = miso_;
    Vprom_if& t = sim_.top();
    t.rst_i = in.rst;
    t.we_i = in.we;
    t.waddr_i = in.waddr;
    t.wdata_i = in.wdata;
    t.raddr_i = in.raddr;
    t.miso_i = in.miso;
    t.eval();
    ASSERT_EQ(t.hit_o != 0, model::PromIf::hit(in.raddr)) << "hit, raddr " << hex(in.raddr);
    sim_.tick();
    model_.step(in);
    const model::PromIfOutputs o = model_.outputs();
    ASSERT_EQ(t.rdata_o, o.rdata) << "rdata at cycle " << cycle_ << ", raddr " << hex(in.raddr)
                                  << " (RTL " << hex(t.rdata_o) << ", model " << hex(o.rdata)
                                  << ")";
    ASSERT_EQ(t.sclk_o != 0, o.sclk) << "sclk at cycle " << cycle_;
    ASSERT_EQ(t.mosi_o != 0, o.mosi) << "mosi at cycle " << cycle_;
    ASSERT_EQ(t.cs_n_o != 0, o.cs_n) << "cs_n at cycle " << cycle_;
    ++cycle_;
    miso_ = flash_.step(cycle_ * kCyclePs, o.cs_n, o.sclk, o.mosi);
  }

  /// The bus side of the dVRK host, one access at a time with `gap` idle cycles after it. Two
  /// requests from the host are at least one minimum Ethernet frame apart (5.1 us at 100 Mb/s,
  /// 250 cycles); the quadlets of one block write come about 5 cycles apart.
  void write(std::uint16_t addr, std::uint32_t data, int gap = 250) {
    model::PromIfInputs in;
    in.we = true;
    in.waddr = addr;
    in.wdata = data;
    step(in);
    idle(gap);
  }
  std::uint32_t read(std::uint16_t addr) {
    model::PromIfInputs in;
    in.raddr = addr;
    step(in);
    const std::uint32_t v = sim_.top().rdata_o;
    idle(250);
    return v;
  }
  void idle(int n) {
    for (int i = 0; i < n && !::testing::Test::HasFatalFailure(); ++i) step({});
  }
  /// Waits for the interface to be idle (status [3:0] = 0), as the host does.
  void waitIdle() {
    for (int i = 0; i < 100000 && !::testing::Test::HasFatalFailure(); ++i) {
      if ((read(0x0008) & 0xFu) == 0) return;
    }
    FAIL() << "PROM interface did not become idle";
  }
  std::uint32_t flashStatus() {  // PromGetStatus: RDSR, then the result
    write(0x0008, 0x05000000);
    waitIdle();
    return read(0x0009);
  }
  void waitFlashReady() {
    for (int i = 0; i < 100000 && !::testing::Test::HasFatalFailure(); ++i) {
      if ((flashStatus() & m25p16::kSrWip) == 0) return;
    }
    FAIL() << "flash stayed busy";
  }

  m25p16::M25p16& flash() { return flash_; }
  const model::PromIf& model() const { return model_; }

 private:
  Sim sim_;
  model::PromIf model_;
  m25p16::M25p16 flash_;
  bool miso_ = true;
  std::uint64_t cycle_ = 0;
};

m25p16::Timing fastTiming() {
  m25p16::Timing t;
  t.page_program_ps = 20'000'000;  // 20 us instead of 0.64 ms
  t.sector_erase_ps = 50'000'000;  // 50 us instead of 0.6 s
  t.bulk_erase_ps = 80'000'000;
  t.write_status_ps = 10'000'000;
  return t;
}

std::uint32_t be32(const std::vector<std::uint8_t>& b, std::size_t k) {
  return static_cast<std::uint32_t>(b[k]) << 24 | static_cast<std::uint32_t>(b[k + 1]) << 16 |
         static_cast<std::uint32_t>(b[k + 2]) << 8 | b[k + 3];
}

TEST(PromIfRtl, MatchesModelEveryCycleOnRandomStimulus) {
  std::mt19937_64 rng(baseSeed() ^ 0x9A0Full);
  Pair p(static_cast<std::uint32_t>(rng()), fastTiming());
  const std::uint64_t cycles = cycleBudget(600'000);
  const std::uint8_t opcodes[] = {0x06, 0x04, 0x05, 0x9F, 0x01, 0x03, 0x0B, 0xD8,
                                  0xC7, 0xB9, 0xAB, 0x00, 0x02, 0xFF, 0x5A};
  std::uniform_int_distribution<int> pct(0, 99);
  int next_k = 0;  // the next in-order block quadlet
  for (std::uint64_t c = 0; c < cycles && !HasFatalFailure(); ++c) {
    model::PromIfInputs in;
    in.rst = pct(rng) == 0 && pct(rng) < 2;  // rare resets, also in the middle of transactions
    const int kind = pct(rng);
    if (kind < 3) {  // a command
      in.we = true;
      in.waddr = 0x0008;
      in.wdata = static_cast<std::uint32_t>(opcodes[rng() % sizeof opcodes]) << 24 |
                 static_cast<std::uint32_t>(rng() & 0xFFFFFF);
    } else if (kind < 25) {  // block quadlets: mostly in order, bursty, sometimes out of order
      in.we = true;
      int k = next_k;
      if (pct(rng) < 5) k = static_cast<int>(rng() % 80);
      if (pct(rng) < 3) k = 0;
      in.waddr = static_cast<std::uint16_t>(0x2000 + k);
      in.wdata = static_cast<std::uint32_t>(rng());
      next_k = (k >= 64) ? 0 : k + 1;
    } else if (kind < 27) {  // junk writes elsewhere (other spaces, other board registers)
      in.we = true;
      in.waddr = static_cast<std::uint16_t>(rng());
      in.wdata = static_cast<std::uint32_t>(rng());
    }
    const int r = pct(rng);
    in.raddr = r < 30   ? 0x0008
               : r < 50 ? 0x0009
               : r < 80 ? static_cast<std::uint16_t>(0x2000 + rng() % 128)
                        : static_cast<std::uint16_t>(rng());
    in.miso = (rng() & 1) != 0;
    // Half the time the flash model answers (so reads return real data), else random MISO.
    p.step(in, (c / 4096) % 2 == 0);
  }
}

TEST(PromIfRtl, StockHostSequenceProgramsAndReadsBackAPage) {
  Pair p(7, fastTiming());
  // PromGetId: RDID, then the result.
  p.write(0x0008, 0x9F000000);
  p.waitIdle();
  EXPECT_EQ(p.read(0x0009), m25p16::kJedecId);
  // PromSectorErase(0x010000): WREN, SE, then RDSR until 0.
  p.flash().load(0x010000, std::vector<std::uint8_t>(512, 0x00));
  p.write(0x0008, 0x06000000);
  p.write(0x0008, 0xD8010000);
  for (int i = 0; i < 10000 && p.flashStatus() != 0 && !HasFatalFailure(); ++i) {
  }
  EXPECT_EQ(p.flash().memory()[0x010000], 0xFF);
  // PromProgramPage(0x010100, 256 bytes): WREN, block write of 65 quadlets (the command, then the
  // data, one quadlet every 5 cycles as the network engine writes them), status, result, WIP.
  std::vector<std::uint8_t> page(256);
  for (std::size_t k = 0; k < page.size(); ++k) page[k] = static_cast<std::uint8_t>(k * 37 + 11);
  p.write(0x0008, 0x06000000);
  p.write(0x2000, 0x02010100, 4);
  for (int q = 0; q < 64; ++q)
    p.write(static_cast<std::uint16_t>(0x2001 + q), be32(page, 4u * q), 4);
  p.waitIdle();
  EXPECT_EQ(p.read(0x0008) & 0xFF000000u, 0u) << "FPGA error bits";
  EXPECT_EQ(p.read(0x0009), 65u) << "quadlets sent, command included";
  p.waitFlashReady();
  for (std::size_t k = 0; k < page.size(); ++k) {
    ASSERT_EQ(p.flash().memory()[0x010100 + k], page[k]) << "flash byte " << k;
  }
  // PromReadData(0x010100, 256): READ, wait, result 64 quadlets, block read of the buffer.
  p.write(0x0008, 0x03010100);
  p.waitIdle();
  EXPECT_EQ(p.read(0x0009), 64u);
  for (int q = 0; q < 64; ++q) {
    ASSERT_EQ(p.read(static_cast<std::uint16_t>(0x2000 + q)), be32(page, 4u * q))
        << "quadlet " << q;
  }
  EXPECT_TRUE(p.flash().violations().empty()) << p.flash().violations().front();
  EXPECT_EQ(p.flash().counters().page_programs, 1u);
  EXPECT_EQ(p.flash().counters().sector_erases, 1u);
  EXPECT_EQ(p.flash().counters().ignored_framing, 0u);
}

TEST(PromIfRtl, CommandWhileBusyIsDroppedAndFlagged) {
  Pair p(11, fastTiming());
  p.write(0x0008, 0x03000000, 0);  // READ: busy for about 4 200 cycles
  p.write(0x0008, 0x06000000, 0);  // dropped
  EXPECT_EQ(p.read(0x0008) & 0x01000000u, 0x01000000u);
  p.waitIdle();
  p.write(0x2005, 0x12345678);  // block quadlet without a start: dropped, flagged
  EXPECT_EQ(p.read(0x0008) & 0x02000000u, 0x02000000u);
  p.write(0x0008, 0x5A000000);  // unknown opcode: nothing sent, flagged
  EXPECT_EQ(p.read(0x0008) & 0x04000000u, 0x04000000u);
  EXPECT_EQ(p.read(0x0008) & 0xFu, 0u);
  EXPECT_EQ(p.flash().counters().instructions, 1u) << "only the READ reached the flash";
}

}  // namespace
}  // namespace petmoco::test
