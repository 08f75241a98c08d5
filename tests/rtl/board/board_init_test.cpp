// SPDX-License-Identifier: MIT
// Board top through the KSZ8851 pins: chip reset, id check, set-up registers (the reference
// firmware's values, the Rev 7 firmware's KSZ8851 driver), retry on a wrong chip id, link changes.
#include <gtest/gtest.h>

#include <cstdint>
#include <map>

#include "board_bench.hpp"

namespace petmoco::test {
namespace {

namespace reg = ksz8851::reg;

void expectNoViolations(const ksz8851::Ksz8851Bfm& chip) {
  for (const auto& v : chip.violations()) ADD_FAILURE() << "cycle " << v.cycle << ": " << v.what;
}

/// The first value the driver wrote to each register.
std::map<std::uint8_t, std::uint16_t> firstWrites(const ksz8851::Ksz8851Bfm& chip) {
  std::map<std::uint8_t, std::uint16_t> first;
  for (const auto& w : chip.regWrites()) first.emplace(w.addr, w.value);
  return first;
}

TEST(BoardInit, ResetsChipThenWritesReferenceSetUp) {
  BoardBench bench(1, 5);
  EXPECT_FALSE(bench.initOk());  // after the power-on reset
  EXPECT_FALSE(bench.top().eth_rst_n_o);
  ASSERT_TRUE(bench.runUntil([&] { return bench.initOk(); }, bench.initBudget()));
  auto& chip = bench.chip();
  EXPECT_GE(chip.resetPulses(), 1u);
  // No access can come before reset + wait (the BFM flags one) and init needs both.
  EXPECT_GE(bench.cycles(), kEthResetCycles + kEthWaitCycles);
  // MAC FA:61:0E:13:94:05 in MARH/MARM/MARL.
  EXPECT_EQ(chip.reg(reg::kMarh), 0xFA61);
  EXPECT_EQ(chip.reg(reg::kMarm), 0x0E13);
  EXPECT_EQ(chip.reg(reg::kMarl), 0x9405);
  // Set-up values as the reference lists them: checksum generation, padding, CRC; then enable.
  const auto first = firstWrites(chip);
  ASSERT_TRUE(first.count(reg::kTxcr) && first.count(reg::kRxcr1));
  EXPECT_EQ(first.at(reg::kTxcr), 0x01EE);
  EXPECT_EQ(first.at(reg::kRxcr1), 0x7CE0);
  EXPECT_EQ(chip.reg(reg::kTxcr), 0x01EF);
  EXPECT_EQ(chip.reg(reg::kRxcr1), 0x7CE1);
  EXPECT_EQ(chip.reg(reg::kRxcr2), 0x001C);
  EXPECT_EQ(chip.reg(reg::kRxfctr) & 0xFF, 0x01);
  EXPECT_EQ(chip.reg(reg::kMahtr1), 0x0008);
  EXPECT_EQ(chip.reg(reg::kIer), 0xA000);
  EXPECT_EQ(chip.reg(reg::kTxfdpr), 0x4000);
  EXPECT_EQ(chip.reg(reg::kRxfdpr), 0x4000);
  EXPECT_EQ(chip.reg(reg::kRxqcr) & 0x0030, 0x0030);  // frame-count threshold, auto-dequeue
  EXPECT_TRUE(bench.linkUp());
  EXPECT_FALSE(bench.eightBitModeSeen());
  // Stays initialized with nothing to do.
  bench.run(5000);
  EXPECT_TRUE(bench.initOk());
  expectNoViolations(chip);
}

TEST(BoardInit, MacLastByteIsTheRotarySwitchBoardId) {
  const std::uint8_t ids[] = {0, 1, 10, 15};
  for (std::uint8_t id : ids) {
    BoardBench bench(2 + id, id);
    ASSERT_TRUE(bench.runUntil([&] { return bench.initOk(); }, bench.initBudget()));
    EXPECT_EQ(bench.chip().reg(reg::kMarl), 0x9400u + id) << "board id " << int{id};
    expectNoViolations(bench.chip());
  }
}

TEST(BoardInit, WrongChipIdKeepsInitLowAndRetriesUntilTheChipAnswers) {
  BoardBench bench(3, 5);
  bench.chip().setChipId(0x1234);
  const std::uint64_t three_tries = 3 * (kEthResetCycles + kEthWaitCycles + 200);
  for (std::uint64_t i = 0; i < three_tries; ++i) {
    bench.tick();
    ASSERT_FALSE(bench.initOk()) << "cycle " << i;
  }
  EXPECT_GE(bench.chip().resetPulses(), 3u);
  EXPECT_EQ(bench.chip().lastResetLowCycles(), kEthResetCycles);  // a retry's reset pulse
  // A chip that answers later is taken: the driver did not wedge.
  bench.chip().setChipId(0x8872);
  EXPECT_TRUE(bench.runUntil([&] { return bench.initOk(); }, bench.initBudget()));
  expectNoViolations(bench.chip());
}

TEST(BoardInit, SilentBusKeepsInitLow) {
  // A chip that drives nothing reads 0xFFFF: CIDER 0xFFFF is not 0x887x.
  BoardBench bench(4, 5);
  bench.chip().setChipId(0xFFFF);
  bench.run(2 * (kEthResetCycles + kEthWaitCycles));
  EXPECT_FALSE(bench.initOk());
  expectNoViolations(bench.chip());
}

TEST(BoardInit, LinkChangeInterruptUpdatesLink) {
  BoardBench bench(5, 5);
  ASSERT_TRUE(bench.runUntil([&] { return bench.initOk(); }, bench.initBudget()));
  ASSERT_TRUE(bench.linkUp());
  bench.chip().setLink(false);
  EXPECT_TRUE(bench.runUntil([&] { return !bench.linkUp(); }, 500));
  EXPECT_EQ(bench.chip().reg(reg::kIsr), 0);  // the driver cleared the interrupt
  bench.chip().setLink(true);
  EXPECT_TRUE(bench.runUntil([&] { return bench.linkUp(); }, 500));
  EXPECT_TRUE(bench.initOk());
  expectNoViolations(bench.chip());
}

}  // namespace
}  // namespace petmoco::test
