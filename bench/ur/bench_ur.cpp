// SPDX-License-Identifier: MIT
// petmoco::ur per-cycle costs: decode per packet (each version), framing a stream, formatting a
// command, and one simulator cycle (UR5, Cartesian speedl).
#include <benchmark/benchmark.h>

#include <vector>

#include "petmoco/ur/command.hpp"
#include "petmoco/ur/connection.hpp"
#include "petmoco/ur/rt_packet.hpp"
#include "petmoco/ursim/controller.hpp"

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

}  // namespace

BENCHMARK_MAIN();
