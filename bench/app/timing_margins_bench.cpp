// SPDX-License-Identifier: MIT
// The measurements behind two safety defaults (docs/safety.md, "Timing margins"), on this machine
// as loaded as it is when the bench runs:
// - BM_DiscoveryReadRtt: the round trip of discovery's quadlet reads against petmoco-vboard
//   (both firmware backends), which BoardOptions::discovery_timeout must cover;
// - BM_MeasurementAge: the age of the newest measurement each 125 Hz UR5 cycle sees, and the
//   gap between cycles, with the 1 kHz encoder interface reading petmoco-vboard and the UR5 loop
//   paced by petmoco-ursim, as petmoco-track runs them; SafetyConfig::max_measurement_age_ns
//   (the stale limit) must cover both.
#include <benchmark/benchmark.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <csignal>
#include <memory>
#include <string>
#include <thread>
#include <vector>

#include "petmoco/app/adapters.hpp"
#include "petmoco/app/encoder_interface.hpp"
#include "petmoco/board/board.hpp"
#include "petmoco/kin/string_platform.hpp"
#include "petmoco/rt/clock.hpp"
#include "petmoco/rt/latest_value.hpp"
#include "petmoco/rt/periodic_task.hpp"
#include "petmoco/ur/rt_client.hpp"
#include "support/child_process.hpp"
#include "support/stall_probes.hpp"

namespace {

using namespace petmoco;
using Clock = std::chrono::steady_clock;

double quantile(std::vector<double> v, double q) {
  if (v.empty()) return 0.0;
  std::sort(v.begin(), v.end());
  const auto i = static_cast<std::size_t>(q * static_cast<double>(v.size() - 1) + 0.5);
  return v[std::min(i, v.size() - 1)];
}

void report(benchmark::State& state, const char* what, const std::vector<double>& ms) {
  const std::string w = what;
  state.counters[w + "_p50_ms"] = quantile(ms, 0.50);
  state.counters[w + "_p99_ms"] = quantile(ms, 0.99);
  state.counters[w + "_p999_ms"] = quantile(ms, 0.999);
  state.counters[w + "_max_ms"] = ms.empty() ? 0.0 : *std::max_element(ms.begin(), ms.end());
}

std::uint16_t portAfter(const std::string& out, const std::string& marker) {
  const auto at = out.find(marker);
  return at == std::string::npos
             ? 0
             : static_cast<std::uint16_t>(std::stoi(out.substr(at + marker.size())));
}

/// state.range(0) quadlet reads (VERSION, one every 2 ms) against a vboard with backend `model`;
/// counts the reads slower than the stock host's 20 ms and than the default discovery timeout.
void BM_DiscoveryReadRtt(benchmark::State& state, const char* model) {
  test::ChildProcess vboard({PETMOCO_VBOARD_EXE, "--firmware", model, "--port", "0"});
  if (!vboard.waitFor("listening on", 60.0)) {
    state.SkipWithError("petmoco-vboard did not start");
    return;
  }
  const std::uint16_t port = portAfter(vboard.out(), "listening on 127.0.0.1:");
  board::BoardOptions options;
  options.timeout = std::chrono::milliseconds(2000);  // measure, do not give up
  options.discovery_timeout = std::chrono::milliseconds(2000);
  auto b = board::Board::open("127.0.0.1", port, options);
  std::vector<double> ms, clean_ms;
  std::size_t over_20 = 0, over_default = 0;
  test::StallProbes probes;
  const double default_ms =
      static_cast<double>(board::BoardOptions{}.discovery_timeout.count()) / 1000.0;
  for (auto _ : state) {
    for (std::int64_t i = 0; i < state.range(0); ++i) {
      const auto t0 = Clock::now();
      b->readQuadlet(board::BoardReg::kVersion);
      const auto t1 = Clock::now();
      const double d = std::chrono::duration<double, std::milli>(t1 - t0).count();
      ms.push_back(d);
      if (!probes.stalled(t0, t1)) clean_ms.push_back(d);
      over_20 += d > 20.0 ? 1 : 0;
      over_default += d > default_ms ? 1 : 0;
      std::this_thread::sleep_for(std::chrono::milliseconds(2));
    }
  }
  report(state, "rtt", ms);
  report(state, "rtt_nostall", clean_ms);
  state.counters["reads"] = static_cast<double>(ms.size());
  state.counters["machine_stalls"] = static_cast<double>(probes.count());
  state.counters["over_20ms"] = static_cast<double>(over_20);
  state.counters["over_default"] = static_cast<double>(over_default);
  vboard.finish(SIGINT);
}
BENCHMARK_CAPTURE(BM_DiscoveryReadRtt, ref, "ref")
    ->Arg(2000)
    ->Iterations(1)
    ->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(BM_DiscoveryReadRtt, rtl, "rtl")
    ->Arg(2000)
    ->Iterations(1)
    ->Unit(benchmark::kMillisecond);

/// state.range(0) seconds of the two loops of petmoco-track (normal priority, no SCHED_FIFO):
/// the 1 kHz encoder interface on vboard (`model`) and a 125 Hz loop paced by ursim's packets
/// that records, at every packet, the newest measurement's age and the gap since the last packet.
void BM_MeasurementAge(benchmark::State& state, const char* model) {
  test::ChildProcess vboard({PETMOCO_VBOARD_EXE, "--firmware", model, "--port", "0"});
  test::ChildProcess ursim({PETMOCO_URSIM_EXE, "--rt-port", "0", "--dashboard-port", "0", "-q"});
  if (!vboard.waitFor("listening on", 60.0) || !ursim.waitFor("dashboard", 30.0)) {
    state.SkipWithError("petmoco-vboard or petmoco-ursim did not start");
    return;
  }
  board::BoardOptions options;
  options.discovery_timeout = std::chrono::milliseconds(2000);
  auto b =
      board::Board::open("127.0.0.1", portAfter(vboard.out(), "listening on 127.0.0.1:"), options);
  ur::RtClientConfig rc;
  rc.port = portAfter(ursim.out(), "rt 127.0.0.1:");
  ur::RtClient client(rc);
  client.connect();
  rt::SteadyClock clock;
  const kin::StringPlatform platform = kin::StringPlatform::proposedGeometry();
  app::BoardMeasurementSource source(*b, clock);
  app::EncoderInterface encoder(platform);
  rt::LatestValue<control::HeadMeasurement> box;
  std::vector<double> age_ms, gap_ms, clean_age_ms, clean_gap_ms;
  test::StallProbes probes;
  for (auto _ : state) {
    std::atomic<bool> stop{false};
    rt::PeriodicTask task(clock, 1'000'000);
    std::thread encoder_thread([&] {
      task.run(
          [&](std::int64_t) {
            encoder.runOnce(source, box);
            return true;
          },
          stop);
    });
    const auto end = Clock::now() + std::chrono::seconds(state.range(0));
    std::int64_t last = -1;
    control::HeadMeasurement m;
    while (Clock::now() < end) {
      if (!client.waitForState(std::chrono::milliseconds(200))) continue;
      const std::int64_t now = clock.nowNs();
      const auto wall = Clock::now();
      box.readLatest(m);  // the newest, or the one held since the last cycle
      if (m.sequence > 0) {
        const double age = static_cast<double>(now - m.t_ns) * 1e-6;
        age_ms.push_back(age);
        const auto from = wall - std::chrono::nanoseconds(now - m.t_ns);
        if (!probes.stalled(from, wall)) clean_age_ms.push_back(age);
      }
      if (last >= 0) {
        const double gap = static_cast<double>(now - last) * 1e-6;
        gap_ms.push_back(gap);
        if (!probes.stalled(wall - std::chrono::nanoseconds(now - last), wall)) {
          clean_gap_ms.push_back(gap);
        }
      }
      last = now;
    }
    stop = true;
    encoder_thread.join();
  }
  report(state, "age", age_ms);
  report(state, "gap", gap_ms);
  report(state, "age_nostall", clean_age_ms);
  report(state, "gap_nostall", clean_gap_ms);
  state.counters["machine_stalls"] = static_cast<double>(probes.count());
  state.counters["cycles"] = static_cast<double>(gap_ms.size());
  for (const double limit : {20.0, 50.0, 100.0}) {
    std::size_t over = 0;
    for (const double a : age_ms) over += a > limit ? 1 : 0;
    state.counters["age_over_" + std::to_string(static_cast<int>(limit)) + "ms"] =
        static_cast<double>(over);
  }
  vboard.finish(SIGINT);
  ursim.finish(SIGINT);
}
BENCHMARK_CAPTURE(BM_MeasurementAge, ref, "ref")->Arg(60)->Iterations(1)->Unit(benchmark::kSecond);
BENCHMARK_CAPTURE(BM_MeasurementAge, rtl, "rtl")->Arg(60)->Iterations(1)->Unit(benchmark::kSecond);

}  // namespace

BENCHMARK_MAIN();
