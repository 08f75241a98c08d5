// SPDX-License-Identifier: MIT
// petmoco_bench_ursim_attack: the packet gaps a well-behaved real-time client sees from
// petmoco-ursim's server under each attack of docs/safety.md ("Servers and clients under attack"),
// side by side with a baseline measured just before on the same server with no attack. The goal
// is p99 gap <= 10 ms under every attack; on a loaded machine the baseline itself can exceed it,
// so the figure to read is the attack's p99 against the baseline's (counter p99_over_base_ms).
//
// Each case: a fresh server (SCHED_FIFO when permitted), 1 s with no attack, then 2 s (the flood:
// 2.5 s) with the attack; gaps that overlap a stall of the whole machine (StallProbes) are left
// out and counted. Counters: base_p99_ms, p99_ms, p99_over_base_ms, max_ms, cpu_p90_ms and
// cpu_max_ms (the server thread's CPU time per cycle), packets, left_out. Run:
//   build/bench/ur/petmoco_bench_ursim_attack
#include <benchmark/benchmark.h>

#include <chrono>
#include <string>

#include "support/tcp_attacks.hpp"
#include "support/ursim_stream.hpp"

namespace {

using namespace std::chrono_literals;
using petmoco::test::Attack;
using petmoco::ursim::UrSimServer;

enum Case : int { kNone, kLongLine, kBadLines, kDashboardLines, kIdleConnections, kFlood };

const char* caseName(int c) {
  switch (c) {
    case kNone:
      return "no attack";
    case kLongLine:
      return "10 MiB line without a newline";
    case kBadLines:
      return "20k bad URScript lines";
    case kDashboardLines:
      return "100 kB dashboard lines";
    case kIdleConnections:
      return "1000 idle connections";
    case kFlood:
      return "3 s flood";
  }
  return "?";
}

Attack attackFor(int c, UrSimServer& server) {
  switch (c) {
    case kLongLine:
      return [&server](const std::atomic<bool>& stop) {
        petmoco::test::sendLongLine(server.rtPort(), 10, "stopl(1.0)\n", stop);
      };
    case kBadLines:
      return [&server](const std::atomic<bool>& stop) {
        petmoco::test::sendBadLines(server.rtPort(), 20000, 200, stop);
      };
    case kDashboardLines:
      return [&server](const std::atomic<bool>& stop) {
        petmoco::test::sendLongLinesDrained(server.dashboardPort(), 100000, stop);
      };
    case kIdleConnections:
      return [&server](const std::atomic<bool>& stop) {
        petmoco::test::holdIdleConnections({server.rtPort(), server.dashboardPort()}, 1000, stop);
      };
    case kFlood:
      return [&server](const std::atomic<bool>& stop) {
        petmoco::test::flood(server.rtPort(), 3s, stop);
      };
    default:
      return petmoco::test::idleUntil;
  }
}

void BM_UrSimStreamUnderAttack(benchmark::State& state) {
  const int c = static_cast<int>(state.range(0));
  for (auto _ : state) {
    UrSimServer server(petmoco::test::attackTestServer());
    server.start();
    const petmoco::test::UrSimStream base =
        petmoco::test::measureUrSimStream(server, petmoco::test::idleUntil, 1000ms);
    const petmoco::test::UrSimStream m = petmoco::test::measureUrSimStream(
        server, attackFor(c, server), c == kFlood ? 2500ms : 2000ms);
    state.counters["base_p99_ms"] = base.gaps.p99_ms;
    state.counters["p99_ms"] = m.gaps.p99_ms;
    state.counters["p99_over_base_ms"] = m.gaps.p99_ms - base.gaps.p99_ms;
    state.counters["max_ms"] = m.gaps.max_ms;
    state.counters["cpu_p90_ms"] = m.p90_cycle_cpu_ms;
    state.counters["cpu_max_ms"] = m.max_cycle_cpu_ms;
    state.counters["packets"] = static_cast<double>(m.gaps.packets);
    state.counters["left_out"] = static_cast<double>(m.gaps.excluded + base.gaps.excluded);
    std::string label = caseName(c);
    label += m.gaps.p99_ms <= 10.0 ? ", p99 <= 10 ms" : ", p99 > 10 ms";
    if (!m.realtime) label += ", normal scheduling (SCHED_FIFO not permitted)";
    state.SetLabel(label);
  }
}
BENCHMARK(BM_UrSimStreamUnderAttack)
    ->DenseRange(kNone, kFlood)
    ->Iterations(1)
    ->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
