// SPDX-License-Identifier: MIT
// Skipping quiet cycles (docs/rtl.md, "Skipping quiet cycles"): a bank driven with skip_i > 0
// whenever it reports settled_o and the coming inputs are identical, against the same bank driven
// one edge per evaluation, compared after every evaluation of the skipping one.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdint>
#include <cstdio>
#include <deque>

#include "Venc_bank.h"
#include "Venc_bank___024root.h"
#include "bank_stimulus.hpp"
#include "petmoco/rtl/rtl_sim.hpp"
#include "rtl_test_env.hpp"

namespace petmoco::test {
namespace {

using Sim = rtl::RtlSim<Venc_bank>;

struct SkipRun {
  std::uint64_t edges = 0;        ///< edges simulated by both
  std::uint64_t evaluations = 0;  ///< evaluations of the skipping bank (each one compared)
  std::uint64_t skipped = 0;      ///< edges merged into another evaluation
  bool ok = true;
};

/// Drives `edges` edges of `stim` into a reference bank (one edge per evaluation) and a skipping
/// bank, comparing both read ports after each evaluation of the skipping bank. `window` bounds
/// how far ahead the driver looks for identical inputs.
template <class Stimulus>
SkipRun runSkipping(std::uint64_t seed, Stimulus& stim, std::uint64_t edges, std::size_t window) {
  Sim ref(static_cast<std::uint32_t>(seed)), skip(static_cast<std::uint32_t>(seed) ^ 0x77u);
  ref.top().skip_i = 0;
  model::EncBankInputs rst;
  rst.rst = true;
  for (int i = 0; i < 2; ++i) {
    applyBankInputs(ref.top(), rst);
    applyBankInputs(skip.top(), rst);
    skip.top().skip_i = 0;
    ref.tick();
    skip.tick();
  }
  std::deque<model::EncBankInputs> ahead;
  model::EncBankInputs last = rst;  // the inputs of the last edge
  SkipRun run;
  while (run.edges < edges) {
    while (ahead.size() < window) ahead.push_back(stim.next());
    const model::EncBankInputs in = ahead.front();
    std::uint64_t extra = 0;
    // Settled, and the lines as at the last edge (a change must be seen edge by edge).
    const bool lines_held = in.a == last.a && in.b == last.b && in.index == last.index;
    if (skip.top().settled_o && lines_held && !in.rst && !in.reg_wen && !in.snap) {
      const std::uint64_t quiet = skip.top().quiet_o;
      while (extra < quiet && extra + 1 < ahead.size() && sameInputs(ahead[extra + 1], in)) ++extra;
    }
    applyBankInputs(skip.top(), in);
    skip.top().skip_i = static_cast<IData>(extra);
    skip.tick();
    for (std::uint64_t k = 0; k <= extra; ++k) {
      applyBankInputs(ref.top(), ahead.front());
      last = ahead.front();
      ahead.pop_front();
      ref.tick();
    }
    run.edges += extra + 1;
    run.skipped += extra;
    ++run.evaluations;
    if (skip.top().reg_rdata_o != ref.top().reg_rdata_o ||
        skip.top().snap_rdata_o != ref.top().snap_rdata_o) {
      ADD_FAILURE() << "seed " << seed << " edge " << run.edges << " (skip " << extra
                    << "): reg_rdata " << hex(skip.top().reg_rdata_o) << " reference "
                    << hex(ref.top().reg_rdata_o) << " (raddr 0x" << std::hex << int(in.reg_raddr)
                    << "), snap_rdata " << hex(skip.top().snap_rdata_o) << " reference "
                    << hex(ref.top().snap_rdata_o) << std::dec;
      run.ok = false;
      return run;
    }
  }
  return run;
}

void report(const char* what, const SkipRun& run) {
  std::printf("%s: %llu edges in %llu evaluations (%.1f edges each), %llu skipped\n", what,
              static_cast<unsigned long long>(run.edges),
              static_cast<unsigned long long>(run.evaluations),
              static_cast<double>(run.edges) /
                  static_cast<double>(std::max<std::uint64_t>(run.evaluations, 1)),
              static_cast<unsigned long long>(run.skipped));
}

// Randomized motion, glitches, writes, snapshots and resets, with read addresses held for a
// while: every evaluated cycle matches the bank that evaluates every edge.
TEST(EncBankSkip, MatchesEveryEdgeBankAtEveryEvaluationOnRandomizedStimulus) {
  BankStimulus stim(baseSeed() + 5000, 2e-5, 2e-5, 1e-4);
  const SkipRun run = runSkipping(baseSeed() + 5000, stim, cycleBudget(3'000'000), 4096);
  ASSERT_TRUE(run.ok);
  EXPECT_GT(run.skipped, run.edges / 4) << "the stimulus should leave quiet stretches to skip";
  report("randomized", run);
}

/// Quiet lines except rare single steps, addresses rarely changing: long skips, and a dwell of
/// more than 2^26 edges through RUN saturation and several sweeps.
class DwellStimulus {
 public:
  explicit DwellStimulus(std::uint64_t seed) : inner_(seed, 0.0, 0.0, 2e-7, quietRates()) {}
  model::EncBankInputs next() {
    ++n_;
    // Every input held still from edge 200000 for 2^26 + 2^20 edges, then motion again.
    if (n_ > 200'000 && n_ < 200'000 + (1ull << 26) + (1ull << 20)) {
      if (!frozen_) {
        held_ = inner_.next();
        held_.rst = held_.reg_wen = held_.snap = false;
        frozen_ = true;
      }
      return held_;
    }
    return inner_.next();
  }

 private:
  static StimulusRates quietRates() {
    StimulusRates r;
    r.glitch = 1e-6;
    r.reset = 0.0;
    return r;
  }
  BankStimulus inner_;
  std::uint64_t n_ = 0;
  bool frozen_ = false;
  model::EncBankInputs held_;
};

TEST(EncBankSkip, MatchesEveryEdgeBankThroughRunSaturation) {
  DwellStimulus stim(baseSeed() + 6000);
  const std::uint64_t edges = 200'000 + (1ull << 26) + (1ull << 21);
  const SkipRun run = runSkipping(baseSeed() + 6000, stim, edges, 1u << 16);
  ASSERT_TRUE(run.ok);
  EXPECT_GT(run.skipped, (1ull << 26) - (1ull << 20));
  report("dwell through saturation", run);
}

}  // namespace
}  // namespace petmoco::test
