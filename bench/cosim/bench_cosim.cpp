// SPDX-License-Identifier: MIT
// The lab's speed: simulated seconds per wall second for the coarse experiment (UR3 replaying the
// shipped head trajectory, the UR5 compensating, strings, firmware, board client, host loops), per
// firmware, without an observer and with the five CSV logs. Each iteration is a fresh lab (board
// discovery included) run for the benchmark's argument in simulated milliseconds.
#include <benchmark/benchmark.h>

#include <chrono>
#include <ctime>
#include <filesystem>
#include <string>

#include "petmoco/cosim/lab.hpp"
#include "petmoco/cosim/lab_logger.hpp"
#include "petmoco/data_files.hpp"
#include "petmoco/motion/trajectory.hpp"

namespace {

using petmoco::cosim::Firmware;

double processCpuSeconds() {
  timespec ts{};
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &ts);
  return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}

void BM_CoarseLab(benchmark::State& state, Firmware firmware, bool logs) {
  if (firmware == Firmware::kRtl && !petmoco::cosim::rtlAvailable()) {
    state.SkipWithError("the RTL is not in this build");
    return;
  }
  petmoco::cosim::LabConfig c;
  c.head = petmoco::motion::readTrajectoryCsv(
      petmoco::requireDataFile("trajectories/opensim_walk1_treadmill_head.csv"));
  c.firmware = firmware;
  const double seconds = static_cast<double>(state.range(0)) * 1e-3;
  const std::string dir = std::string(PETMOCO_BENCH_OUT) + "/logs";
  std::filesystem::create_directories(dir);
  double simulated = 0.0, wall = 0.0, cpu = 0.0;
  std::uint64_t edges = 0;
  for (auto _ : state) {
    const auto wall0 = std::chrono::steady_clock::now();
    const double cpu0 = processCpuSeconds();
    petmoco::cosim::Lab lab(c);
    if (logs) {
      petmoco::cosim::LabLogger log(dir, c.platform);
      lab.run(seconds, &log);
      log.close();
    } else {
      lab.run(seconds);
    }
    cpu += processCpuSeconds() - cpu0;
    wall += std::chrono::duration<double>(std::chrono::steady_clock::now() - wall0).count();
    simulated += lab.stats().simulated_s;
    edges += lab.stats().string_edges;
  }
  // Simulated seconds per second of wall time (what a user waits) and of this process's CPU time
  // (what the lab costs; on a shared, loaded machine the wall figure also holds the waiting).
  state.counters["sim_s_per_wall_s"] = simulated / wall;
  state.counters["sim_s_per_cpu_s"] = simulated / cpu;
  state.counters["string_edges_per_sim_s"] = static_cast<double>(edges) / simulated;
}

BENCHMARK_CAPTURE(BM_CoarseLab, model, Firmware::kModel, false)
    ->Arg(15000)
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime()
    ->MinTime(3.0);
BENCHMARK_CAPTURE(BM_CoarseLab, model_logs, Firmware::kModel, true)
    ->Arg(15000)
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime()
    ->MinTime(3.0);
BENCHMARK_CAPTURE(BM_CoarseLab, rtl, Firmware::kRtl, false)
    ->Arg(200)
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime()
    ->Iterations(1);

}  // namespace

BENCHMARK_MAIN();
