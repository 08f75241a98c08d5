// SPDX-License-Identifier: MIT
// Reference-model speed: simulated 49.152 MHz sysclk cycles per second, one channel and the bank.
#include <benchmark/benchmark.h>

#include <cstdint>
#include <vector>

#include "petmoco/model/enc_bank.hpp"
#include "petmoco/model/enc_channel.hpp"
#include "petmoco/plant/string_encoder.hpp"
#include "petmoco/proto/registers.hpp"

namespace {

using petmoco::proto::kSysclkHz;
constexpr std::size_t kPatternLen = 1u << 16;  // cycles in the precomputed stimulus

// Quadrature stimulus for 8 channels over kPatternLen cycles, with an index every 3000 counts.
// Channel k moves one count every `base + step * k` cycles.
struct Pattern {
  std::vector<std::uint32_t> a, b, index;
  Pattern(unsigned base, unsigned step) : a(kPatternLen), b(kPatternLen), index(kPatternLen) {
    for (std::size_t s = 0; s < kPatternLen; ++s) {
      for (unsigned k = 0; k < 8; ++k) {
        const auto pos = static_cast<std::int64_t>(s / (base + step * k));
        const petmoco::plant::QuadratureLevels l = petmoco::plant::levelsAt(pos, 3000);
        a[s] |= static_cast<std::uint32_t>(l.a) << k;
        b[s] |= static_cast<std::uint32_t>(l.b) << k;
        index[s] |= static_cast<std::uint32_t>(l.index) << k;
      }
    }
  }
};

// state.range(0) = 0: string speeds, 500 mm/s down to about 60 mm/s at 60 counts/mm (an edge every
// 1638 + 1800 k cycles); 1: a stress case with an edge every 37 + 23 k cycles (the filters are
// busy most of the time).
const Pattern& pattern(std::int64_t which) {
  static const Pattern string_speeds(1638, 1800);
  static const Pattern stress(37, 23);
  return which == 0 ? string_speeds : stress;
}

void setRates(benchmark::State& state, std::int64_t cycles) {
  state.SetItemsProcessed(cycles);
  // Simulated seconds per wall second: the ratio to real time.
  state.counters["x_realtime"] =
      benchmark::Counter(static_cast<double>(cycles) / kSysclkHz, benchmark::Counter::kIsRate);
}

void BM_ChannelMoving(benchmark::State& state) {
  const Pattern& p = pattern(state.range(0));
  petmoco::model::EncChannel ch;
  petmoco::model::EncChannelInputs in;
  std::size_t i = 0;
  std::int64_t cycles = 0;
  for (auto _ : state) {
    for (int n = 0; n < 1024; ++n) {
      in.a = p.a[i] & 1u;
      in.b = p.b[i] & 1u;
      in.index = p.index[i] & 1u;
      ch.step(in);
      i = (i + 1) & (kPatternLen - 1);
    }
    cycles += 1024;
    benchmark::DoNotOptimize(ch.state().count);
  }
  setRates(state, cycles);
}
BENCHMARK(BM_ChannelMoving)->Arg(0)->Arg(1);

void BM_ChannelIdle(benchmark::State& state) {
  petmoco::model::EncChannel ch;
  const petmoco::model::EncChannelInputs in;
  std::int64_t cycles = 0;
  for (auto _ : state) {
    for (int n = 0; n < 1024; ++n) ch.step(in);
    cycles += 1024;
    benchmark::DoNotOptimize(ch.state().run);
  }
  setRates(state, cycles);
}
BENCHMARK(BM_ChannelIdle);

void BM_BankAllChannelsMoving(benchmark::State& state) {
  const Pattern& p = pattern(state.range(0));
  petmoco::model::EncBank bank(8);
  petmoco::model::EncBankInputs in;
  std::size_t i = 0;
  std::int64_t cycles = 0;
  for (auto _ : state) {
    for (int n = 0; n < 1024; ++n) {
      in.a = p.a[i];
      in.b = p.b[i];
      in.index = p.index[i];
      in.reg_raddr = static_cast<std::uint8_t>(i);  // a read every cycle, sweeping all addresses
      in.snap = (i & 0x3FFF) == 0;                  // a snapshot every 16384 cycles (1/3 ms)
      in.snap_raddr = static_cast<std::uint8_t>(i % 48);
      bank.step(in);
      i = (i + 1) & (kPatternLen - 1);
    }
    cycles += 1024;
    benchmark::DoNotOptimize(bank.regRdata());
  }
  setRates(state, cycles);
}
BENCHMARK(BM_BankAllChannelsMoving)->Arg(0)->Arg(1);

}  // namespace

BENCHMARK_MAIN();
