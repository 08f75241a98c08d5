// SPDX-License-Identifier: MIT
// Per-sample cost of the streaming Savitzky-Golay and moving-average filters (and batch SG).
#include <benchmark/benchmark.h>

#include <cmath>
#include <vector>

#include "petmoco/filter/moving_average.hpp"
#include "petmoco/filter/savgol.hpp"

namespace {

// A 4096-sample noisy sine, cycled through, so the input is not constant.
const std::vector<double>& input() {
  static const std::vector<double> x = [] {
    std::vector<double> v(4096);
    for (std::size_t i = 0; i < v.size(); ++i) {
      v[i] = 20.0 * std::sin(0.01 * static_cast<double>(i)) + 0.01 * static_cast<double>(i % 7);
    }
    return v;
  }();
  return x;
}

// Args: window, order, deriv.
void BM_StreamingSavgolPush(benchmark::State& state) {
  petmoco::filter::StreamingSavgol sg(static_cast<int>(state.range(0)),
                                      static_cast<int>(state.range(1)),
                                      static_cast<int>(state.range(2)), 1e-3);
  const std::vector<double>& x = input();
  std::size_t i = 0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(sg.push(x[i]));
    i = (i + 1) & 4095;
  }
  state.SetItemsProcessed(state.iterations());
}
BENCHMARK(BM_StreamingSavgolPush)
    ->Args({17, 4, 0})
    ->Args({17, 4, 1})
    ->Args({17, 4, 2})
    ->Args({31, 4, 1})
    ->Args({101, 4, 1});

void BM_MovingAveragePush(benchmark::State& state) {
  petmoco::filter::MovingAverage ma(static_cast<int>(state.range(0)));
  const std::vector<double>& x = input();
  std::size_t i = 0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(ma.push(x[i]));
    i = (i + 1) & 4095;
  }
  state.SetItemsProcessed(state.iterations());
}
BENCHMARK(BM_MovingAveragePush)->Arg(30)->Arg(300);

// The whole-record filter (offline, allocates), per call on the 900-sample head record length.
void BM_SavgolFilter900(benchmark::State& state) {
  const std::vector<double> x(input().begin(), input().begin() + 900);
  petmoco::filter::SavgolOptions o;
  o.deriv = static_cast<int>(state.range(0));
  o.delta = 1.0 / 60.0;
  for (auto _ : state) {
    benchmark::DoNotOptimize(petmoco::filter::savgolFilter(x, o));
  }
  state.SetItemsProcessed(state.iterations() * 900);
}
BENCHMARK(BM_SavgolFilter900)->Arg(0)->Arg(1);

}  // namespace

BENCHMARK_MAIN();
