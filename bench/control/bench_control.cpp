// SPDX-License-Identifier: MIT
// Compute time of the 1 kHz encoder-interface cycle (goal < 5 us) and the 125 Hz UR5 loop step,
// and the period jitter of a real 1 kHz absolute-deadline loop on this machine.
#include <benchmark/benchmark.h>

#include <array>
#include <cmath>
#include <string>
#include <vector>

#include "petmoco/app/encoder_interface.hpp"
#include "petmoco/app/ur5_loop.hpp"
#include "petmoco/control/safety.hpp"
#include "petmoco/filter/edge_timing_kalman.hpp"
#include "petmoco/rt/periodic_task.hpp"

namespace {

using namespace petmoco;
constexpr std::int64_t kMs = 1'000'000;

/// Counts at a pose of a slow head-like motion (IK, rounded), one per millisecond.
std::vector<control::EncoderSample> movingSamples(const kin::StringPlatform& platform, int n) {
  std::vector<control::EncoderSample> out;
  out.reserve(static_cast<std::size_t>(n));
  for (int k = 0; k < n; ++k) {
    const double t = 1e-3 * k;
    const kin::Pose p = kin::Pose::fromXyzRpyDeg(10.0 * std::sin(2.0 * t), 5.0 * std::sin(1.3 * t),
                                                 3.0 * std::sin(0.7 * t), 4.0 * std::sin(1.1 * t),
                                                 3.0 * std::sin(0.9 * t), 5.0 * std::sin(1.7 * t));
    const kin::Vector6 c = platform.countsFromLengths(platform.lengths(p));
    control::EncoderSample s;
    s.t_ns = (k + 1) * kMs;
    for (int i = 0; i < 6; ++i) {
      s.counts[static_cast<std::size_t>(i)] = static_cast<std::int32_t>(std::lround(c[i]));
    }
    out.push_back(s);
  }
  return out;
}

/// Edge timing consistent with the counts of `samples` (a string moving at the count rate
/// between samples, ideal edges): for the edge-timing estimator.
void addTiming(std::vector<control::EncoderSample>& samples) {
  constexpr double kTick = 1.0 / 49.152e6;
  for (std::size_t k = 1; k < samples.size(); ++k) {
    control::EncoderSample& s = samples[k];
    for (std::size_t i = 0; i < 6; ++i) {
      const double rate = (s.counts[i] - samples[k - 1].counts[i]) / 1e-3;
      filter::EdgeTiming& t = s.timing[i];
      t.timing = true;
      t.tick_s = kTick;
      const double speed = std::max(std::fabs(rate), 10.0);
      t.cycle_s = 4.0 / speed;
      t.qtr1_s = t.qtr5_s = 1.0 / speed;
      t.since_edge_s = 0.3 / speed;
      t.positive = t.last_edge_up = rate >= 0;
      t.cycle_valid = t.acceleration_valid = std::fabs(rate) >= 10.0;
      s.count_rates_cps[static_cast<int>(i)] = t.cycle_valid ? rate : 0.0;
    }
    s.rates_valid = true;
    s.timing_valid = true;
  }
}

/// One encoder-interface cycle: lengths, warm FK, Jacobian solve, then 12 moving averages (the
/// paper, args 1/0 with/without the FK condition number) or 6 edge-timing Kalman filters, FK of
/// their lengths and two Jacobian solves (ours, arg 2); publish.
void BM_EncoderInterfaceCycle(benchmark::State& state) {
  const kin::StringPlatform platform = kin::StringPlatform::proposedGeometry();
  app::EncoderInterfaceConfig config;
  config.fk.compute_condition = state.range(0) != 0;
  if (state.range(0) == 2) config.estimator = app::Estimator::kEdgeTimingKalman;
  app::EncoderInterface encoder(platform, config);
  rt::LatestValue<control::HeadMeasurement> box;
  auto samples = movingSamples(platform, 4096);
  addTiming(samples);
  std::size_t k = 0;
  for (auto _ : state) {
    box.publish(encoder.process(samples[k]));
    k = (k + 1) % samples.size();
    if (k == 0) encoder.reset();  // the sample times restart; keep FK warm from nominal
  }
  state.SetLabel(state.range(0) == 2           ? "edge-timing Kalman, with FK condition"
                 : config.fk.compute_condition ? "moving average, with FK condition number"
                                               : "moving average, no condition number");
}
BENCHMARK(BM_EncoderInterfaceCycle)->Arg(1)->Arg(0)->Arg(2);

/// The six edge-timing Kalman filters alone (one 1 kHz cycle of the estimator).
void BM_EdgeTimingKalmanSixStrings(benchmark::State& state) {
  const kin::StringPlatform platform = kin::StringPlatform::proposedGeometry();
  auto samples = movingSamples(platform, 4096);
  addTiming(samples);
  std::array<filter::EdgeTimingKalman, 6> kf;
  std::size_t k = 1;
  double t = 0.0;
  for (auto _ : state) {
    t += 1e-3;
    const control::EncoderSample& s = samples[k];
    for (std::size_t i = 0; i < 6; ++i) {
      filter::EdgeSample in;
      in.count = s.counts[i];
      in.velocity_cps = s.count_rates_cps[static_cast<int>(i)];
      in.acceleration_cps2 = s.count_accel_cps2[static_cast<int>(i)];
      in.timing = s.timing[i];
      benchmark::DoNotOptimize(kf[i].update(in, t).velocity);
    }
    k = k + 1 < samples.size() ? k + 1 : 1;
  }
}
BENCHMARK(BM_EdgeTimingKalmanSixStrings);

/// One UR5 loop step: robot and measurement checks (incl. clearance), equation 1, limits.
void BM_Ur5LoopStep(benchmark::State& state) {
  app::Ur5Loop loop;
  control::HeadMeasurement m;
  m.fk_status = kin::FkStatus::kConverged;
  m.T_ring_helmet = kin::Pose::fromXyzRpyDeg(4.0, -2.0, 1.0, 1.0, -2.0, 3.0);
  m.e_x << 4.0, -2.0, 1.0, 0.017, -0.035, 0.052;
  m.e_xdot << 20.0, -10.0, 5.0, 0.1, 0.05, -0.1;
  control::RobotState robot;
  robot.ready = true;
  std::int64_t t = 0;
  for (auto _ : state) {
    t += 8 * kMs;
    m.t_ns = t;
    robot.t_ns = t;
    const app::Ur5Cycle& c = loop.step(robot, &m, t);
    benchmark::DoNotOptimize(c.command.twist.data());
    // The robot follows the command (the plausibility monitor checks that it does).
    robot.tcp_twist = c.command.twist;
    robot.tcp_twist_target = c.command.twist;
  }
  if (loop.stopped()) {
    const std::string why =
        std::string("the loop stopped: ") + control::toString(loop.safety().firstStop().reason);
    state.SkipWithError(why.c_str());
  }
}
BENCHMARK(BM_Ur5LoopStep);

/// One UR5 loop step with the predictive compensator (arg: controller period in ms): checks, the
/// response-model prediction (three passes over the horizon), the predicted pose's checks
/// (clearance again), limits.
void BM_Ur5LoopStepPredictive(benchmark::State& state) {
  app::Ur5LoopConfig cfg;
  cfg.controller = app::Ur5Controller::kPredictive;
  cfg.nominal_period_s = 1e-3 * static_cast<double>(state.range(0));
  app::Ur5Loop loop(cfg);
  control::HeadMeasurement m;
  m.fk_status = kin::FkStatus::kConverged;
  m.T_ring_helmet = kin::Pose::fromXyzRpyDeg(4.0, -2.0, 1.0, 1.0, -2.0, 3.0);
  m.e_x << 4.0, -2.0, 1.0, 0.017, -0.035, 0.052;
  m.e_xdot << 20.0, -10.0, 5.0, 0.1, 0.05, -0.1;
  m.e_xddot << 200.0, -100.0, 50.0, 1.0, 0.5, -1.0;
  control::RobotState robot;
  robot.ready = true;
  robot.has_target = true;
  std::int64_t t = 0;
  const std::int64_t period = state.range(0) * kMs;
  for (auto _ : state) {
    t += period;
    m.t_ns = t;
    robot.t_ns = t;
    const app::Ur5Cycle& c = loop.step(robot, &m, t);
    benchmark::DoNotOptimize(c.command.twist.data());
    // The robot follows the command (the plausibility monitor checks that it does).
    robot.tcp_twist = c.command.twist;
    robot.tcp_twist_target = c.command.twist;
  }
  if (loop.stopped()) {
    const std::string why =
        std::string("the loop stopped: ") + control::toString(loop.safety().firstStop().reason);
    state.SkipWithError(why.c_str());
  }
}
BENCHMARK(BM_Ur5LoopStepPredictive)->Arg(8)->Arg(2);

/// The clearance check alone (120 ellipse points).
void BM_BoreClearance(benchmark::State& state) {
  const kin::Pose p = kin::Pose::fromXyzRpyDeg(4.0, -2.0, 1.0, 1.0, -2.0, 3.0);
  const control::ClearanceConfig config;
  for (auto _ : state) benchmark::DoNotOptimize(control::boreClearanceMm(p, config));
}
BENCHMARK(BM_BoreClearance);

/// LatestValue publish + read of a HeadMeasurement (one thread: the copy cost).
void BM_LatestValueHeadMeasurement(benchmark::State& state) {
  rt::LatestValue<control::HeadMeasurement> box;
  control::HeadMeasurement m, out;
  for (auto _ : state) {
    ++m.sequence;
    box.publish(m);
    box.readNew(out);
    benchmark::DoNotOptimize(out.sequence);
  }
}
BENCHMARK(BM_LatestValueHeadMeasurement);

/// A real 1 kHz loop (SteadyClock, clock_nanosleep TIMER_ABSTIME) running the encoder-interface
/// cycle for state.range(0) cycles; reports period and wake-up lateness p50/p99/max in us.
/// range(1) = 1 asks for SCHED_FIFO (reported in the label; needs the privilege).
void BM_RealLoop1kHzJitter(benchmark::State& state) {
  const kin::StringPlatform platform = kin::StringPlatform::proposedGeometry();
  app::EncoderInterface encoder(platform);
  rt::LatestValue<control::HeadMeasurement> box;
  const auto samples = movingSamples(platform, 4096);
  const bool fifo = state.range(1) != 0 && rt::tryRealtimePriority(80);
  rt::SteadyClock clock;
  rt::PeriodicTask task(clock, kMs);
  std::atomic<bool> stop{false};
  for (auto _ : state) {
    std::size_t k = 0;
    task.stats().reset();
    task.run(
        [&](std::int64_t) {
          box.publish(encoder.process(samples[k]));
          k = (k + 1) % samples.size();
          return true;
        },
        stop, static_cast<std::uint64_t>(state.range(0)));
  }
  const rt::StatsSummary period = rt::summarize(task.stats().period);
  const rt::StatsSummary late = rt::summarize(task.stats().lateness);
  const rt::StatsSummary jitter = rt::summarize(task.stats().period_error);
  const rt::StatsSummary compute = rt::summarize(task.stats().compute);
  state.counters["period_p50_us"] = period.p50_us;
  state.counters["period_p99_us"] = period.p99_us;
  state.counters["period_min_us"] = period.min_us;
  state.counters["period_max_us"] = period.max_us;
  state.counters["jitter_p50_us"] = jitter.p50_us;
  state.counters["jitter_p99_us"] = jitter.p99_us;
  state.counters["jitter_max_us"] = jitter.max_us;
  state.counters["late_p50_us"] = late.p50_us;
  state.counters["late_p99_us"] = late.p99_us;
  state.counters["late_max_us"] = late.max_us;
  state.counters["compute_p50_us"] = compute.p50_us;
  state.counters["compute_p99_us"] = compute.p99_us;
  state.counters["compute_max_us"] = compute.max_us;
  state.counters["overruns"] = static_cast<double>(task.stats().overruns);
  state.SetLabel(fifo ? "SCHED_FIFO 80" : "SCHED_OTHER");
}
BENCHMARK(BM_RealLoop1kHzJitter)
    ->Args({5000, 0})
    ->Args({5000, 1})
    ->Iterations(1)
    ->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
