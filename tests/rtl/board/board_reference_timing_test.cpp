// SPDX-License-Identifier: MIT
// The board top with its reference chip timing (the reference firmware's, eth_short_timing_i = 0
// as fpga1394_top ties it: RSTn low 10 ms, then 42.7 ms before the first access): 2.6 million
// sysclk cycles from power-up to init_ok.
#include <gtest/gtest.h>

#include <cstdint>

#include "board_bench.hpp"

namespace petmoco::test {
namespace {

TEST(BoardReferenceTiming, ChipResetIs10msAndTheFirstAccessComes42msLater) {
  // The datasheet's timing: reset >= 10 ms; the BFM's own ready time (1 ms) is shorter than
  // the driver's wait, so only the driver's parameters are measured here.
  BoardBench bench(7, 5, ksz8851::Timing{}, ChipTiming::kReference);
  ASSERT_TRUE(bench.runUntil([&] { return bench.initOk(); }, bench.initBudget()));
  const auto& chip = bench.chip();
  EXPECT_EQ(chip.resetPulses(), 1u);
  // 10.0 ms at 49.152 MHz, plus the FPGA's own power-on reset (16 cycles) at power-up.
  EXPECT_GE(chip.lastResetLowCycles(), kRefEthResetCycles);
  EXPECT_LE(chip.lastResetLowCycles(), kRefEthResetCycles + 16);
  ASSERT_GT(chip.firstAccessCycle(), chip.resetEndCycle());
  const std::uint64_t wait = chip.firstAccessCycle() - chip.resetEndCycle();
  EXPECT_GE(wait, kRefEthWaitCycles);  // 42.7 ms
  EXPECT_LE(wait, kRefEthWaitCycles + 4);
  // Power-up to init_ok: reset + wait + the 18 set-up accesses (12 cycles each), 52.7 ms.
  EXPECT_LE(bench.cycles(), 16 + kRefEthResetCycles + kRefEthWaitCycles + 18 * 12 + 50);
  for (const auto& v : chip.violations()) ADD_FAILURE() << "cycle " << v.cycle << ": " << v.what;
}

}  // namespace
}  // namespace petmoco::test
