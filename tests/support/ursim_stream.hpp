// SPDX-License-Identifier: MIT
// Test and bench helper: a well-behaved real-time client's view of a UrSimServer's stream while
// an attack runs (stream_gaps.hpp, tcp_attacks.hpp), with the server's own CPU time per cycle.
// Header-only: the including target links petmoco::sim_ursim.
#pragma once

#include <chrono>

#include "petmoco/ur/rt_client.hpp"
#include "petmoco/ursim/server.hpp"
#include "support/stream_gaps.hpp"

namespace petmoco::test {

struct UrSimStream {
  StreamGaps gaps;
  double max_cycle_cpu_ms = 0.0;  ///< the server thread's own CPU time in its longest cycle
  double p90_cycle_cpu_ms = 0.0;  ///< ... and its 90th percentile over the window's cycles
  bool realtime = false;          ///< server and client ran SCHED_FIFO
};

/// A server configuration on ephemeral ports, its loop SCHED_FIFO as with petmoco-ursim --rt.
inline ursim::ServerConfig attackTestServer() {
  ursim::ServerConfig cfg;
  cfg.rt_port = 0;
  cfg.dashboard_port = 0;
  cfg.realtime_priority = 50;
  return cfg;
}

/// A real-time client (SCHED_FIFO, as a control loop runs) connects to `server`, streams for
/// 100 ms, then measures its stream over `window` while `attack` runs (measureUnderAttack); the
/// server's cycle statistics are reset when the window starts.
inline UrSimStream measureUrSimStream(ursim::UrSimServer& server, const Attack& attack,
                                      std::chrono::milliseconds window) {
  UrSimStream m;
  const RealtimeScope client_rt(40);
  ur::RtClientConfig cc;
  cc.port = server.rtPort();
  ur::RtClient client(cc);
  client.connect();
  const auto lead_end = std::chrono::steady_clock::now() + std::chrono::milliseconds(100);
  while (std::chrono::steady_clock::now() < lead_end) {
    client.waitForState(std::chrono::milliseconds(20));
  }
  m.realtime = client_rt.active() && server.realtime();
  m.gaps = measureUnderAttack(packetsOf(client), attack, window, [&] { server.resetCycleStats(); });
  m.max_cycle_cpu_ms = static_cast<double>(server.maxCycleCpuNs()) * 1e-6;
  m.p90_cycle_cpu_ms = static_cast<double>(server.cycleCpuQuantileNs(0.9)) * 1e-6;
  return m;
}

}  // namespace petmoco::test
