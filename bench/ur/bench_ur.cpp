// SPDX-License-Identifier: MIT
// petmoco::ur per-cycle costs: decode per packet (each version), framing a stream, formatting a
// command, and one simulator cycle (UR5, Cartesian speedl).
#include <benchmark/benchmark.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <vector>

#include "petmoco/ur/command.hpp"
#include "petmoco/ur/connection.hpp"
#include "petmoco/ur/rt_client.hpp"
#include "petmoco/ur/rt_packet.hpp"
#include "petmoco/ur/rtde_client.hpp"
#include "petmoco/ur/rtde_program.hpp"
#include "petmoco/ursim/controller.hpp"
#include "petmoco/ursim/rtde_in_process.hpp"
#include "petmoco/ursim/server.hpp"

namespace {

using petmoco::ur::RtVersion;

std::vector<std::uint8_t> packetOf(RtVersion v) {
  petmoco::ursim::ControllerConfig cfg;
  cfg.version = v;
  petmoco::ursim::UrController c(cfg);
  c.step();
  std::vector<std::uint8_t> p(petmoco::ur::kMaxRtPacketSize);
  p.resize(c.packet(p.data(), p.size()));
  return p;
}

void BM_DecodePacket(benchmark::State& state) {
  const auto v = petmoco::ur::kAllRtVersions[static_cast<std::size_t>(state.range(0))];
  const auto p = packetOf(v);
  petmoco::ur::RobotState s;
  for (auto _ : state) {
    benchmark::DoNotOptimize(petmoco::ur::decodeRtPacket(p.data(), p.size(), s));
    benchmark::DoNotOptimize(s);
  }
  state.SetLabel(std::string(petmoco::ur::rtVersionName(v)) + " (" + std::to_string(p.size()) +
                 " B)");
  state.SetBytesProcessed(static_cast<std::int64_t>(state.iterations() * p.size()));
}
BENCHMARK(BM_DecodePacket)->DenseRange(0, 8);

// A ByteStream that forwards to the simulator's stream during set-up and afterwards replays one
// recorded data package forever (reads) and discards writes: the RTDE client alone.
class ReplayStream final : public petmoco::ur::ByteStream {
 public:
  explicit ReplayStream(petmoco::ur::ByteStream& setup) : setup_(&setup) {}
  void replay(std::vector<std::uint8_t> bytes) {
    bytes_ = std::move(bytes);
    setup_ = nullptr;
  }
  /// The next cycle's package becomes readable (once).
  void arm() noexcept { armed_ = true; }
  long read(std::uint8_t* buf, std::size_t cap, std::chrono::microseconds t) noexcept override {
    if (setup_ != nullptr) return setup_->read(buf, cap, t);
    if (!armed_) return 0;
    const std::size_t n = std::min(cap, bytes_.size() - pos_);
    std::copy(bytes_.begin() + static_cast<long>(pos_),
              bytes_.begin() + static_cast<long>(pos_ + n), buf);
    pos_ = (pos_ + n) % bytes_.size();
    if (pos_ == 0) armed_ = false;
    return static_cast<long>(n);
  }
  bool write(const std::uint8_t* p, std::size_t n) noexcept override {
    return setup_ == nullptr || setup_->write(p, n);
  }
  bool isOpen() const noexcept override { return true; }

 private:
  petmoco::ur::ByteStream* setup_;
  std::vector<std::uint8_t> bytes_;
  std::size_t pos_ = 0;
  bool armed_ = false;
};

petmoco::ursim::ControllerConfig eSeries() {
  petmoco::ursim::ControllerConfig cfg;
  cfg.version = RtVersion::kV5_10;
  cfg.period_s = 0.002;
  return cfg;
}

// One RTDE cycle of the client alone: cut and decode one 18-field data package (as ursim's
// session sends it) into RobotState, then write one speedl into the registers.
void BM_RtdeClientCycle(benchmark::State& state) {
  petmoco::ursim::UrController controller(eSeries());
  petmoco::ursim::InProcessRtdeStream sim(controller);
  ReplayStream stream(sim);
  petmoco::ur::RtdeClient client(stream);
  client.setup();
  controller.step();
  stream.replay(sim.captureCycle());
  petmoco::ur::SpeedL s;
  s.twist = {0.01, 0.02, -0.03, 0.1, 0.0, 0.2};
  s.acceleration = 5.0;
  s.time_s = 0.008;
  for (auto _ : state) {
    stream.arm();
    benchmark::DoNotOptimize(client.waitForState(std::chrono::microseconds(0)));
    benchmark::DoNotOptimize(client.send(s));
  }
  if (client.stats().packets != static_cast<std::uint64_t>(state.iterations())) {
    state.SkipWithError("not one package per cycle");
  }
  state.SetLabel("decode 1 data package + write 1 command");
}
BENCHMARK(BM_RtdeClientCycle);

// One 2 ms cycle in lock-step: the simulator steps (UR5, the control program running speedl from
// the registers), its session encodes the outputs, the client decodes them and answers.
void BM_RtdeLockStepCycle(benchmark::State& state) {
  petmoco::ursim::UrController controller(eSeries());
  petmoco::ursim::InProcessRtdeStream sim(controller);
  petmoco::ur::RtdeClient client(sim);
  client.setup();
  petmoco::ursim::submitProgram(controller, petmoco::ur::rtde::formatControlScript(25.0, 0.002));
  petmoco::ur::SpeedL s;
  s.twist = {0.0, 0.0, 0.0, 0.0, 0.0, 0.0};
  s.acceleration = 5.0;
  s.time_s = 0.008;
  for (auto _ : state) {
    controller.step();
    benchmark::DoNotOptimize(client.waitForState(std::chrono::microseconds(0)));
    benchmark::DoNotOptimize(client.send(s));
  }
  state.SetLabel("simulator step + session + client");
}
BENCHMARK(BM_RtdeLockStepCycle);

// Framing + decode + missed-cycle accounting of a stream fed in 1500-byte reads.
void BM_StreamFeed(benchmark::State& state) {
  const auto one = packetOf(RtVersion::kV3_14);
  std::vector<std::uint8_t> bytes;
  for (int i = 0; i < 64; ++i) {
    auto p = one;
    petmoco::ur::storeBeDouble(p.data() + 4, 0.008 * i);
    bytes.insert(bytes.end(), p.begin(), p.end());
  }
  petmoco::ur::RtStream stream;
  petmoco::ur::ConnectionStats stats;
  for (auto _ : state) {
    stream.reset();
    for (std::size_t i = 0; i < bytes.size(); i += 1500) {
      benchmark::DoNotOptimize(
          stream.feed(bytes.data() + i, std::min<std::size_t>(1500, bytes.size() - i), stats));
    }
  }
  state.SetItemsProcessed(static_cast<std::int64_t>(state.iterations() * 64));  // packets
}
BENCHMARK(BM_StreamFeed);

void BM_FormatSpeedL(benchmark::State& state) {
  petmoco::ur::SpeedL s;
  s.twist = {0.0123, -0.0456, 0.0789, 0.012, -0.034, 0.056};
  petmoco::ur::FormatOptions opt;
  opt.style = state.range(0) == 0 ? petmoco::ur::CommandStyle::kUrScript
                                  : petmoco::ur::CommandStyle::kSawUniversalRobot;
  char line[256];
  for (auto _ : state) {
    benchmark::DoNotOptimize(petmoco::ur::formatCommand(s, {}, opt, line, sizeof line));
    benchmark::ClobberMemory();
  }
  state.SetLabel(state.range(0) == 0 ? "urscript" : "saw");
}
BENCHMARK(BM_FormatSpeedL)->Arg(0)->Arg(1);

void BM_SimulatorCycle(benchmark::State& state) {
  petmoco::ursim::UrController c;
  for (auto _ : state) {
    // Back and forth (2 s each way) so the arm stays in its workspace.
    if (c.cycles() % 10 == 0) {
      c.submitScript((c.cycles() / 250) % 2 == 0 ? "speedl([0.05,0.02,0,0,0,0.05],1.0,0.1)"
                                                 : "speedl([-0.05,-0.02,0,0,0,-0.05],1.0,0.1)");
    }
    c.step();
    if (c.protectiveStopped()) state.SkipWithError("protective stop");
  }
}
BENCHMARK(BM_SimulatorCycle);

// petmoco-ursim's server on loopback with the socket client, in wall time: packet intervals
// (pacing jitter) and the command-to-target latency (speedl sent right after a packet until the
// first packet whose target TCP speed moved; the model says two cycles, ref. docs/ur.md).
void BM_LoopbackServer(benchmark::State& state) {
  using Clock = std::chrono::steady_clock;
  petmoco::ursim::ServerConfig cfg;
  cfg.rt_port = 0;
  cfg.dashboard_port = 0;
  petmoco::ursim::UrSimServer server(cfg);
  server.start();
  petmoco::ur::RtClientConfig cc;
  cc.port = server.rtPort();
  petmoco::ur::RtClient client(cc);
  client.connect();
  std::vector<double> intervals, latencies;
  for (auto _ : state) {
    auto last = Clock::now();
    client.waitForState(std::chrono::milliseconds(100));
    last = Clock::now();
    for (int i = 0; i < 250; ++i) {
      client.waitForState(std::chrono::milliseconds(100));
      const auto now = Clock::now();
      intervals.push_back(std::chrono::duration<double, std::milli>(now - last).count());
      last = now;
    }
    for (int trial = 0; trial < 10; ++trial) {
      client.waitForState(std::chrono::milliseconds(100));
      petmoco::ur::SpeedL s;
      s.twist = {0.01, 0, 0, 0, 0, 0};
      s.acceleration = 10.0;
      s.time_s = 0.1;
      const auto t0 = Clock::now();
      client.send(s);
      while (std::fabs(client.latest().tcp_speed_target[0]) == 0.0) {
        client.waitForState(std::chrono::milliseconds(100));
      }
      latencies.push_back(std::chrono::duration<double, std::milli>(Clock::now() - t0).count());
      client.send(petmoco::ur::StopL{10.0});
      while (std::fabs(client.latest().tcp_speed[0]) > 0.0 ||
             std::fabs(client.latest().tcp_speed_target[0]) > 0.0) {
        client.waitForState(std::chrono::milliseconds(100));
      }
    }
  }
  auto mean = [](const std::vector<double>& v) {
    double m = 0;
    for (double x : v) m += x;
    return v.empty() ? 0.0 : m / static_cast<double>(v.size());
  };
  std::vector<double> dev;
  for (double x : intervals) dev.push_back(std::fabs(x - 8.0));
  std::sort(dev.begin(), dev.end());
  state.counters["interval_mean_ms"] = mean(intervals);
  state.counters["interval_dev_p99_ms"] = dev.empty() ? 0.0 : dev[dev.size() * 99 / 100];
  state.counters["cmd_to_target_ms"] = mean(latencies);
  state.counters["missed_cycles"] = static_cast<double>(client.stats().missed_cycles);
  server.stop();
}
BENCHMARK(BM_LoopbackServer)->Iterations(1)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
