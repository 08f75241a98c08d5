// SPDX-License-Identifier: MIT
// Benchmarks of petmoco::board: decodeFeedback alone, readFeedback over the in-process transport
// (client + codec + decode, no sockets), and the full readFeedback round trip over loopback UDP
// against petmoco-vboard (--model ref and rtl): N reads paced at 1 kHz, p50/p99/max latency and
// heap allocations per read (a counting operator new on this thread).
#include <benchmark/benchmark.h>

#include <algorithm>
#include <array>
#include <chrono>
#include <csignal>
#include <memory>
#include <string>
#include <thread>
#include <vector>

#include "petmoco/board/board.hpp"
#include "support/alloc_counter.hpp"
#include "support/child_process.hpp"
#include "support/fake_board.hpp"

namespace {

using petmoco::board::Board;
using petmoco::board::Feedback;
using petmoco::board::ReadStatus;

/// A realistic block: every channel moving (as fake_board, with timing quadlets filled).
petmoco::test::FakeBoard& movingFake(petmoco::test::FakeBoard& fake) {
  for (int k = 0; k < 8; ++k) {
    const auto ch = static_cast<std::size_t>(k);
    fake.block()[12 + ch] = 0x00800000u + 1000u * static_cast<std::uint32_t>(k);
    fake.block()[20 + ch] = 0x40000000u | 49152u;
    fake.block()[28 + ch] = 0x40000000u | (8u << 26) | 12000u;
    fake.block()[36 + ch] = 0x40000000u | (8u << 26) | 12576u;
    fake.block()[44 + ch] = 0x40000000u | 1000u;
    fake.block()[52 + ch] = 0x12800BB8u;
  }
  return fake;
}

void BM_DecodeFeedback(benchmark::State& state) {
  petmoco::test::FakeBoard fake;
  movingFake(fake);
  std::array<std::uint8_t, 240> bytes{};
  for (std::size_t i = 0; i < 60; ++i) {
    const std::uint32_t q = fake.block()[i];
    for (std::size_t b = 0; b < 4; ++b)
      bytes[4 * i + b] = static_cast<std::uint8_t>(q >> (24 - 8 * b));
  }
  Feedback fb;
  const petmoco::board::FeedbackConfig config;
  const std::uint64_t before = petmoco::test::allocationCount();
  for (auto _ : state) {
    petmoco::board::decodeFeedback(bytes.data(), bytes.size(), config, fb);
    benchmark::DoNotOptimize(fb);
  }
  state.counters["allocs_per_decode"] =
      static_cast<double>(petmoco::test::allocationCount() - before) /
      static_cast<double>(state.iterations());
}
BENCHMARK(BM_DecodeFeedback);

void BM_ReadFeedbackInProcess(benchmark::State& state) {
  petmoco::test::FakeBoard fake;
  movingFake(fake);
  petmoco::net::InProcessTransport transport(fake);
  Board board(transport, 0x7F000001);
  Feedback fb;
  const std::uint64_t before = petmoco::test::allocationCount();
  for (auto _ : state) {
    if (board.readFeedback(fb) != ReadStatus::kOk) state.SkipWithError("read failed");
    benchmark::DoNotOptimize(fb);
  }
  state.counters["allocs_per_read"] =
      static_cast<double>(petmoco::test::allocationCount() - before) /
      static_cast<double>(state.iterations());
}
BENCHMARK(BM_ReadFeedbackInProcess);

#ifdef PETMOCO_VBOARD_EXE
double percentile(std::vector<double> v, double p) {
  if (v.empty()) return 0.0;
  std::sort(v.begin(), v.end());
  const auto i = static_cast<std::size_t>(p * static_cast<double>(v.size() - 1) + 0.5);
  return v[std::min(i, v.size() - 1)];
}

/// state.range(0) reads paced at 1 kHz against a vboard child with the given backend.
void BM_ReadFeedbackVboard(benchmark::State& state, const char* model) {
  petmoco::test::ChildProcess vboard({PETMOCO_VBOARD_EXE, "--firmware", model, "--port", "0",
                                      "--amplitudes", "2,4,6,8,10,12,14,16"});
  if (!vboard.waitFor("listening on", 30.0)) {
    state.SkipWithError("petmoco-vboard did not start");
    return;
  }
  const std::string& out = vboard.out();
  const auto at = out.find("listening on 127.0.0.1:");
  const auto port = static_cast<std::uint16_t>(std::stoi(out.substr(at + 23)));
  petmoco::board::BoardOptions options;
  options.timeout = std::chrono::milliseconds(200);
  options.feedback_timeout = std::chrono::milliseconds(20);  // the stock host's timeout
  auto board = Board::open("127.0.0.1", port, options);
  const auto n = static_cast<std::size_t>(state.range(0));
  std::vector<double> us;
  us.reserve(n);
  Feedback fb;
  std::size_t failures = 0, late = 0;
  std::uint64_t allocations = 0;
  for (auto _ : state) {
    for (int i = 0; i < 20; ++i) board->readFeedback(fb);  // warm up
    auto next = std::chrono::steady_clock::now();
    const std::uint64_t before = petmoco::test::allocationCount();
    for (std::size_t i = 0; i < n; ++i) {
      next += std::chrono::milliseconds(1);
      const auto t0 = std::chrono::steady_clock::now();
      const ReadStatus s = board->readFeedback(fb);
      const auto t1 = std::chrono::steady_clock::now();
      if (s != ReadStatus::kOk) ++failures;
      us.push_back(std::chrono::duration<double, std::micro>(t1 - t0).count());
      if (t1 > next) {
        ++late;  // the read ran past the next period: start the next one at once
        next = t1;
      } else {
        std::this_thread::sleep_until(next);
      }
    }
    allocations = petmoco::test::allocationCount() - before;
  }
  state.counters["reads"] = static_cast<double>(us.size());
  state.counters["p50_us"] = percentile(us, 0.50);
  state.counters["p99_us"] = percentile(us, 0.99);
  state.counters["max_us"] = us.empty() ? 0.0 : *std::max_element(us.begin(), us.end());
  state.counters["failures"] = static_cast<double>(failures);
  state.counters["late"] = static_cast<double>(late);
  state.counters["allocs_per_read"] = static_cast<double>(allocations) / static_cast<double>(n);
  state.counters["board_time_s"] = fb.time_s;
  vboard.finish(SIGINT);
}
BENCHMARK_CAPTURE(BM_ReadFeedbackVboard, ref, "ref")
    ->Arg(10000)
    ->Iterations(1)
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();
BENCHMARK_CAPTURE(BM_ReadFeedbackVboard, rtl, "rtl")
    ->Arg(10000)
    ->Iterations(1)
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();
#endif

}  // namespace

BENCHMARK_MAIN();
