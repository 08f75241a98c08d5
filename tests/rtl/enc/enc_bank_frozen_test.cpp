// SPDX-License-Identifier: MIT
// The restructured encoder bank against the frozen copy of the bank as it was before the
// simulation-speed restructuring (tests/rtl/frozen): both read ports compared at every cycle on
// randomized motion, glitches, bus writes, snapshots and resets. The restructuring must not
// change one bit of behaviour. The frozen bank runs with two evaluations per cycle, the
// restructured one with one, so this also holds the harness's one-evaluation drive to the old one.
#include <gtest/gtest.h>

#include <cstdint>
#include <cstdio>

#include "Venc_bank.h"
#include "Venc_bank___024root.h"
#include "Vfrozen_enc_bank.h"
#include "Vfrozen_enc_bank___024root.h"
#include "bank_stimulus.hpp"
#include "petmoco/rtl/rtl_sim.hpp"
#include "rtl_test_env.hpp"

namespace petmoco::test {
namespace {

static_assert(rtl::RtlSim<Venc_bank>::kOneEvalPerCycle,
              "this Verilator's clock-edge state is unknown to rtl_sim.hpp: one evaluation per "
              "cycle is not in effect");

/// Cycles compared before the first difference (all of them if none).
std::uint64_t runAgainstFrozen(std::uint64_t seed, std::uint64_t cycles, double write_rate,
                               double snap_rate) {
  rtl::RtlSim<Venc_bank> now(static_cast<std::uint32_t>(seed));
  rtl::RtlSim<Vfrozen_enc_bank> frozen(static_cast<std::uint32_t>(seed) ^ 0x5A5Au);
  frozen.setTwoEvalsPerCycle(true);
  now.top().skip_i = 0;
  BankStimulus stim(seed, write_rate, snap_rate);
  model::EncBankInputs rst;
  rst.rst = true;
  for (int i = 0; i < 2; ++i) {
    applyBankInputs(now.top(), rst);
    applyBankInputs(frozen.top(), rst);
    now.tick();
    frozen.tick();
  }
  for (std::uint64_t n = 0; n < cycles; ++n) {
    const auto in = stim.next();
    applyBankInputs(now.top(), in);
    applyBankInputs(frozen.top(), in);
    now.tick();
    frozen.tick();
    if (now.top().reg_rdata_o != frozen.top().reg_rdata_o ||
        now.top().snap_rdata_o != frozen.top().snap_rdata_o) {
      ADD_FAILURE() << "seed " << seed << " cycle " << n << ": reg_rdata "
                    << hex(now.top().reg_rdata_o) << " frozen " << hex(frozen.top().reg_rdata_o)
                    << " (raddr 0x" << std::hex << int(in.reg_raddr) << "), snap_rdata "
                    << hex(now.top().snap_rdata_o) << " frozen " << hex(frozen.top().snap_rdata_o)
                    << " (snap_raddr " << std::dec << int(in.snap_raddr) << ")";
      return n;
    }
  }
  return cycles;
}

TEST(EncBankFrozen, MatchesFrozenBankEveryCycleOnRandomizedMotionAndBusTraffic) {
  const std::uint64_t budget = cycleBudget(1'500'000);
  const std::uint64_t compared = runAgainstFrozen(baseSeed() + 3000, budget, 2e-4, 2e-3);
  EXPECT_EQ(compared, budget);
  std::printf("compared %llu cycles\n", static_cast<unsigned long long>(compared));
}

TEST(EncBankFrozen, MatchesFrozenBankUnderWriteAndSnapshotStorm) {
  const std::uint64_t budget = cycleBudget(500'000);
  const std::uint64_t compared = runAgainstFrozen(baseSeed() + 4000, budget, 0.05, 0.2);
  EXPECT_EQ(compared, budget);
  std::printf("compared %llu cycles\n", static_cast<unsigned long long>(compared));
}

}  // namespace
}  // namespace petmoco::test
