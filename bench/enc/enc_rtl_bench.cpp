// SPDX-License-Identifier: MIT
// Speed of the Verilated encoder bank and channel, side by side with the frozen copy of the bank
// from before the simulation-speed restructuring (tests/rtl/frozen, driven as it was: two
// evaluations per cycle) and the reference model on the same stimulus, in simulated sysclk cycles
// per second and as a ratio to real time (49.152 MHz). Two stimuli: all eight strings moving fast
// (every cycle evaluated), and head-like motion, where the restructured bank skips quiet cycles.
#include <benchmark/benchmark.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <vector>

#include "Venc_bank.h"
#include "Venc_bank___024root.h"
#include "Venc_channel.h"
#include "Venc_channel___024root.h"
#include "Vfrozen_enc_bank.h"
#include "Vfrozen_enc_bank___024root.h"
#include "petmoco/model/enc_bank.hpp"
#include "petmoco/model/enc_channel.hpp"
#include "petmoco/plant/string_encoder.hpp"
#include "petmoco/rtl/quiet_run.hpp"
#include "petmoco/rtl/rtl_sim.hpp"
#include "rtl_lines.hpp"

namespace {

using petmoco::bench::kChannels;
using petmoco::bench::kStimulusCycles;
using petmoco::bench::kSysclkHz;
using petmoco::bench::report;
using petmoco::bench::stimulus;

/// Every input but the lines and the read address at its idle value: no register write, no
/// snapshot (the host takes one per real-time block read, once a millisecond). Unset, the ports
/// would keep their randomized power-up values, for instance a snapshot at every cycle.
template <class Top>
void idleInputs(Top& t) {
  t.reg_wen_i = 0;
  t.reg_waddr_i = 0;
  t.reg_wdata_i = 0;
  t.reg_raddr_i = 0;
  t.snap_i = 0;
  t.snap_raddr_i = 0;
}

/// The bank (restructured or frozen) on the moving stimulus, every cycle evaluated, a register
/// read address that changes every cycle.
template <class Top>
void bank8Moving(benchmark::State& state, petmoco::rtl::RtlSim<Top>& sim) {
  const auto& lines = stimulus();
  idleInputs(sim.top());
  sim.reset(2);
  std::uint64_t cycles = 0;
  std::size_t n = 0;
  for (auto _ : state) {
    for (int i = 0; i < 4096; ++i, n = (n + 1) & (kStimulusCycles - 1)) {
      auto& t = sim.top();
      t.enc_a_i = lines[n].a;
      t.enc_b_i = lines[n].b;
      t.enc_i_i = lines[n].i;
      t.reg_raddr_i = static_cast<CData>(0x15 + (n & 0x70));
      sim.tick();
    }
    cycles += 4096;
    benchmark::DoNotOptimize(sim.top().reg_rdata_o);
  }
  report(state, cycles);
}

void BM_RtlBank8Moving(benchmark::State& state) {
  petmoco::rtl::RtlSim<Venc_bank> sim(1);
  sim.top().skip_i = 0;
  bank8Moving(state, sim);
}
BENCHMARK(BM_RtlBank8Moving);

/// The bank as it was before the restructuring, driven as it was (two evaluations per cycle).
void BM_FrozenBank8Moving(benchmark::State& state) {
  petmoco::rtl::RtlSim<Vfrozen_enc_bank> sim(1);
  sim.setTwoEvalsPerCycle(true);
  bank8Moving(state, sim);
}
BENCHMARK(BM_FrozenBank8Moving);

/// The frozen bank with one evaluation per cycle: the driver's share of the speed-up.
void BM_FrozenBank8MovingOneEval(benchmark::State& state) {
  petmoco::rtl::RtlSim<Vfrozen_enc_bank> sim(1);
  bank8Moving(state, sim);
}
BENCHMARK(BM_FrozenBank8MovingOneEval);

using petmoco::bench::headMotion;

void reportHead(benchmark::State& state, std::uint64_t cycles, std::uint64_t evals) {
  report(state, cycles);
  state.counters["cycles_per_eval"] = static_cast<double>(cycles) / static_cast<double>(evals);
  state.counters["stretches"] = static_cast<double>(headMotion().size() - 1);
}

/// The restructured bank on head-like motion, quiet cycles skipped (rtl::runHeld).
void BM_RtlBank8HeadMotionSkipping(benchmark::State& state) {
  const auto& st = headMotion();
  petmoco::rtl::RtlSim<Venc_bank> sim(1);
  sim.top().skip_i = 0;
  idleInputs(sim.top());
  sim.top().reg_raddr_i = 0x15;
  sim.reset(2);
  std::uint64_t cycles = 0, evals = 0;
  for (auto _ : state) {
    for (std::size_t i = 0; i + 1 < st.size(); ++i) {
      auto& t = sim.top();
      t.enc_a_i = st[i].lines.a;
      t.enc_b_i = st[i].lines.b;
      t.enc_i_i = st[i].lines.index;
      const std::uint64_t n = st[i + 1].start - st[i].start;
      evals += petmoco::rtl::runHeld(sim, n, false);
      cycles += n;
    }
    benchmark::DoNotOptimize(sim.top().reg_rdata_o);
  }
  reportHead(state, cycles, evals);
}
BENCHMARK(BM_RtlBank8HeadMotionSkipping)->Unit(benchmark::kMillisecond);

/// The same motion, every cycle evaluated, on a bank with no skipping: the first `kHeadCycles`
/// cycles of it (a full pass would take minutes).
template <class Top>
void bank8HeadEveryCycle(benchmark::State& state, petmoco::rtl::RtlSim<Top>& sim) {
  constexpr std::uint64_t kHeadCycles = 1u << 22;
  const auto& st = headMotion();
  idleInputs(sim.top());
  sim.top().reg_raddr_i = 0x15;
  sim.reset(2);
  std::uint64_t cycles = 0;
  for (auto _ : state) {
    for (std::size_t i = 0; i + 1 < st.size() && st[i].start < kHeadCycles; ++i) {
      auto& t = sim.top();
      t.enc_a_i = st[i].lines.a;
      t.enc_b_i = st[i].lines.b;
      t.enc_i_i = st[i].lines.index;
      const std::uint64_t n = std::min(st[i + 1].start, kHeadCycles) - st[i].start;
      for (std::uint64_t k = 0; k < n; ++k) sim.tick();
      cycles += n;
    }
    benchmark::DoNotOptimize(sim.top().reg_rdata_o);
  }
  report(state, cycles);
}

void BM_RtlBank8HeadMotionEveryCycle(benchmark::State& state) {
  petmoco::rtl::RtlSim<Venc_bank> sim(1);
  sim.top().skip_i = 0;
  bank8HeadEveryCycle(state, sim);
}
BENCHMARK(BM_RtlBank8HeadMotionEveryCycle)->Unit(benchmark::kMillisecond);

void BM_FrozenBank8HeadMotionEveryCycle(benchmark::State& state) {
  petmoco::rtl::RtlSim<Vfrozen_enc_bank> sim(1);
  sim.setTwoEvalsPerCycle(true);
  bank8HeadEveryCycle(state, sim);
}
BENCHMARK(BM_FrozenBank8HeadMotionEveryCycle)->Unit(benchmark::kMillisecond);

void BM_ModelBank8Moving(benchmark::State& state) {
  const auto& lines = stimulus();
  petmoco::model::EncBank bank(kChannels);
  petmoco::model::EncBankInputs in;
  std::uint64_t cycles = 0;
  std::size_t n = 0;
  for (auto _ : state) {
    for (int i = 0; i < 4096; ++i, n = (n + 1) & (kStimulusCycles - 1)) {
      in.a = lines[n].a;
      in.b = lines[n].b;
      in.index = lines[n].i;
      in.reg_raddr = static_cast<std::uint8_t>(0x15 + (n & 0x70));
      bank.step(in);
    }
    cycles += 4096;
    benchmark::DoNotOptimize(bank.regRdata());
  }
  report(state, cycles);
}
BENCHMARK(BM_ModelBank8Moving);

void BM_RtlChannelMoving(benchmark::State& state) {
  const auto& lines = stimulus();
  petmoco::rtl::RtlSim<Venc_channel> sim(1);
  sim.top().load_i = 0;  // no register write (as idleInputs)
  sim.top().load_value_i = 0;
  sim.top().ctrl_we_i = 0;
  sim.top().ctrl_arm_i = 0;
  sim.top().ctrl_clear_i = 0;
  sim.reset(2);
  std::uint64_t cycles = 0;
  std::size_t n = 0;
  for (auto _ : state) {
    for (int i = 0; i < 4096; ++i, n = (n + 1) & (kStimulusCycles - 1)) {
      auto& t = sim.top();
      t.enc_a_i = lines[n].a & 1u;
      t.enc_b_i = lines[n].b & 1u;
      t.enc_i_i = lines[n].i & 1u;
      sim.tick();
    }
    cycles += 4096;
    benchmark::DoNotOptimize(sim.top().enc_data_o);
  }
  report(state, cycles);
}
BENCHMARK(BM_RtlChannelMoving);

}  // namespace

BENCHMARK_MAIN();
