// SPDX-License-Identifier: MIT
// Speed of the Verilated encoder bank and channel, side by side with the reference model on the
// same stimulus, in simulated sysclk cycles per second and as a ratio to real time (49.152 MHz).
#include <benchmark/benchmark.h>

#include <cmath>
#include <cstdint>
#include <vector>

#include "Venc_bank.h"
#include "Venc_channel.h"
#include "petmoco/model/enc_bank.hpp"
#include "petmoco/model/enc_channel.hpp"
#include "petmoco/plant/string_encoder.hpp"
#include "petmoco/proto/registers.hpp"
#include "petmoco/rtl/rtl_sim.hpp"

namespace {

using petmoco::proto::kSysclkHz;
constexpr int kChannels = 8;
constexpr std::size_t kStimulusCycles = 1 << 20;

/// One cycle of the eight lines, precomputed so the benchmark times only the simulation.
struct Lines {
  std::uint8_t a, b, i;
};

/// All eight strings moving: 2 Hz sines of 2..16 mm, the fastest ~200 mm/s, sped up 16x so that
/// 2^20 cycles hold plenty of edges (every channel moves on every stretch of the buffer).
const std::vector<Lines>& stimulus() {
  static const std::vector<Lines> lines = [] {
    std::vector<Lines> v(kStimulusCycles);
    const petmoco::plant::StringEncoder enc;
    for (std::size_t n = 0; n < kStimulusCycles; ++n) {
      Lines l{0, 0, 0};
      for (int k = 0; k < kChannels; ++k) {
        const double t = 16.0 * static_cast<double>(n) / kSysclkHz;
        const double len = 120.0 + 2.0 * (k + 1) * std::sin(2.0 * M_PI * 2.0 * t + k);
        const auto lv = enc.levelsFor(len);
        l.a = static_cast<std::uint8_t>(l.a | (lv.a << k));
        l.b = static_cast<std::uint8_t>(l.b | (lv.b << k));
        l.i = static_cast<std::uint8_t>(l.i | (lv.index << k));
      }
      v[n] = l;
    }
    return v;
  }();
  return lines;
}

void report(benchmark::State& state, std::uint64_t cycles) {
  state.counters["cycles_per_s"] =
      benchmark::Counter(static_cast<double>(cycles), benchmark::Counter::kIsRate);
  state.counters["x_real_time"] =
      benchmark::Counter(static_cast<double>(cycles) / kSysclkHz, benchmark::Counter::kIsRate);
}

void BM_RtlBank8Moving(benchmark::State& state) {
  const auto& lines = stimulus();
  petmoco::rtl::RtlSim<Venc_bank> sim(1);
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
BENCHMARK(BM_RtlBank8Moving);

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
