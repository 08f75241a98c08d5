// SPDX-License-Identifier: MIT
// UrSimServer under attack (docs/safety.md, "Servers and clients under attack"): while one client
// sends a 10 MiB line, 20k bad script lines, 100 kB dashboard lines, holds 1000 idle connections
// or floods, a well-behaved real-time client's stream keeps flowing, the server's own work per
// cycle stays bounded, the attack's input is handled as documented and the log stays bounded.
//
// What is asserted here holds on a loaded machine: the server thread's CPU time per cycle (its own
// clock: preemption by other processes is not counted), no gap of the stream over 250 ms outside
// a stall of the machine itself, the packet count. The 10 ms p99 goal is a wall-clock figure that
// a shared machine's load moves; it is measured side by side with a no-attack baseline in the
// benchmark petmoco_bench_ursim_attack (bench/ur/attack_bench.cpp), not asserted here.
#include <gtest/gtest.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cstdio>
#include <string>
#include <thread>

#include "petmoco/ursim/server.hpp"
#include "support/tcp_attacks.hpp"
#include "support/ursim_stream.hpp"

namespace {

using namespace std::chrono_literals;
using Clock = std::chrono::steady_clock;
using petmoco::test::Attack;
using petmoco::test::StreamGaps;
using petmoco::ursim::ServerConfig;
using petmoco::ursim::UrSimServer;

constexpr auto kWindow = 500ms;  // 62 packets at 125 Hz
constexpr std::uint64_t kExpected = 62;

using Measured = petmoco::test::UrSimStream;

Measured streamUnderAttack(UrSimServer& server, const Attack& attack) {
  return petmoco::test::measureUrSimStream(server, attack, kWindow);
}

void expectStreamKeepsFlowing(const Measured& m, const char* attack) {
  const StreamGaps& g = m.gaps;
  std::printf(
      "%s: %llu packets in %lld ms%s; gaps p50 %.2f ms, p99 %.2f ms, max %.2f ms (%.2f ms with "
      "the machine's stalls); server cycle CPU p90 %.3f ms, max %.3f ms; %zu gaps left out (the "
      "machine stalled %.0f ms)\n",
      attack, static_cast<unsigned long long>(g.packets), static_cast<long long>(kWindow.count()),
      m.realtime ? " (server and client SCHED_FIFO)" : " (normal scheduling)", g.p50_ms, g.p99_ms,
      g.max_ms, g.max_any_ms, m.p90_cycle_cpu_ms, m.max_cycle_cpu_ms, g.excluded, g.stalled_ms);
  EXPECT_FALSE(g.lost) << attack << ": the well-behaved client lost its stream";
  // The server's own work per cycle, whatever the machine's load: a quarter of the 8 ms period in
  // 9 of 10 cycles (the old attacks cost that in every cycle they lasted). Not the largest: on a
  // virtual machine a thread's CPU clock also runs while the machine is stalled (one cycle of
  // 77.9 ms was seen with no work).
  EXPECT_LE(m.p90_cycle_cpu_ms, 2.0) << attack;
  // The server catches up after a late cycle, so the count holds under load; a server slowed by
  // the attack (1000 idle connections once gave 96 Hz) sends fewer.
  EXPECT_GE(g.packets, kExpected * 8 / 10) << attack;
  if (g.gaps_ms.size() < kExpected / 2) {
    GTEST_SKIP() << attack << ": the machine stalled too often to judge the gaps (" << g.excluded
                 << " of " << g.excluded + g.gaps_ms.size() << " overlap a stall)";
  }
  // Never stalled for long (the attacks once held it for 1 s, 5 s, or for good; the 160 ms of
  // the 10 MiB line were CPU, caught above). Not tighter: on the loaded 2-core development VM,
  // gaps up to 100 ms that no stall probe saw occurred with and without an attack, while the
  // server thread's work stayed under 0.5 ms a cycle (loopback delivery waits for the kernel).
  EXPECT_LE(g.max_ms, 250.0) << attack << ": the stream stopped for " << g.max_ms << " ms";
}

ServerConfig freePorts() { return petmoco::test::attackTestServer(); }

// The same measurement with no attack: the machine's own jitter, for comparison.
TEST(UrSimAttack, NoAttackBaseline) {
  UrSimServer server(freePorts());
  server.start();
  expectStreamKeepsFlowing(streamUnderAttack(server, petmoco::test::idleUntil), "no attack");
}

TEST(UrSimAttack, TenMebibyteLineWithoutNewline) {
  UrSimServer server(freePorts());
  server.start();
  const Measured m = streamUnderAttack(server, [&](const std::atomic<bool>& stop) {
    // The whole line and the one after it are sent, even after the window.
    petmoco::test::sendLongLine(server.rtPort(), 10, "stopl(1.0)\n", stop, true);
  });
  expectStreamKeepsFlowing(m, "10 MiB line");
  // The long line was refused as such, logged with its start only, and the line after it ran
  // (the server reads 64 KiB per client and cycle: 10 MiB take 1.3 s).
  for (int k = 0; k < 500; ++k) {
    std::uint64_t accepted = 0;
    server.withController([&](petmoco::ursim::UrController& c) { accepted = c.scriptsAccepted(); });
    if (accepted > 0) break;
    std::this_thread::sleep_for(10ms);
  }
  server.withController([](petmoco::ursim::UrController& c) {
    EXPECT_EQ(c.scriptsRejected(), 1u);
    EXPECT_EQ(c.scriptsAccepted(), 1u);
    ASSERT_FALSE(c.log().empty());
    std::size_t longest = 0;
    bool reported = false;
    for (const std::string& line : c.log()) {
      longest = std::max(longest, line.size());
      reported = reported || line.find("line longer than 4096 bytes") != std::string::npos;
    }
    EXPECT_TRUE(reported);
    EXPECT_LE(longest, 300u) << "a log line holds the whole junk";
  });
  EXPECT_EQ(server.linesTooLong(), 1u);
}

TEST(UrSimAttack, TwentyThousandBadScriptLinesAndTheLogStaysBounded) {
  UrSimServer server(freePorts());
  std::atomic<std::uint64_t> log_lines{0};
  std::atomic<std::uint64_t> log_bytes{0};
  server.withController([&](petmoco::ursim::UrController& c) {
    c.setLogSink([&](std::string_view line) {
      ++log_lines;
      log_bytes += line.size();
    });
  });
  const auto t0 = Clock::now();
  server.start();
  const Measured m = streamUnderAttack(server, [&](const std::atomic<bool>& stop) {
    petmoco::test::sendBadLines(server.rtPort(), 20000, 200, stop);
  });
  expectStreamKeepsFlowing(m, "20k bad lines");
  std::uint64_t rejected = 0;
  server.withController([&](petmoco::ursim::UrController& c) { rejected = c.scriptsRejected(); });
  const std::uint64_t lines = log_lines.load(), bytes = log_bytes.load();
  const double elapsed_s = std::chrono::duration<double>(Clock::now() - t0).count();
  // 16 lines per cycle are handled (the rest wait in the kernel): over 0.6 s, hundreds.
  EXPECT_GT(rejected, 300u) << "the bad lines were handled";
  // At most 20 lines a second reach the log, plus one "suppressed" note a second.
  const auto seconds = static_cast<std::uint64_t>(elapsed_s) + 2;
  EXPECT_LE(lines, 21 * seconds) << "over " << elapsed_s << " s";
  EXPECT_LE(bytes, 21 * seconds * 300) << "over " << elapsed_s << " s";
}

TEST(UrSimAttack, HundredKilobyteDashboardLines) {
  UrSimServer server(freePorts());
  server.start();
  const Measured m = streamUnderAttack(server, [&](const std::atomic<bool>& stop) {
    petmoco::test::sendLongLinesDrained(server.dashboardPort(), 100000, stop);
  });
  expectStreamKeepsFlowing(m, "100 kB dashboard lines");
  EXPECT_GT(server.linesTooLong(), 0u);
}

TEST(UrSimAttack, ThousandIdleConnections) {
  UrSimServer server(freePorts());
  server.start();
  int closed_by_server = 0;
  const Measured m = streamUnderAttack(server, [&](const std::atomic<bool>& stop) {
    closed_by_server =
        petmoco::test::holdIdleConnections({server.rtPort(), server.dashboardPort()}, 1000, stop);
  });
  expectStreamKeepsFlowing(m, "1000 idle connections");
  // Connections over the limits (16 real-time and 8 dashboard clients) were closed at once.
  EXPECT_GE(closed_by_server, 1000 - 16 - 8) << "the server kept every idle connection";
}

TEST(UrSimAttack, Flood) {
  UrSimServer server(freePorts());
  server.start();
  const Measured m = streamUnderAttack(server, [&](const std::atomic<bool>& stop) {
    petmoco::test::flood(server.rtPort(), 3s, stop);
  });
  expectStreamKeepsFlowing(m, "flood");
  // The server thread stops promptly afterwards.
  const auto t0 = Clock::now();
  server.stop();
  EXPECT_LT(Clock::now() - t0, 500ms);
}

}  // namespace
