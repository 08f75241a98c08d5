// SPDX-License-Identifier: MIT
// UrSimServer under attack: while one client sends a 10 MiB line, 20k bad script lines, 100 kB
// dashboard lines, holds 1000 idle connections or floods for 3 s, a well-behaved client still gets
// its packet every 8 ms (p99 gap <= 10 ms), and the log stays bounded.
#include <arpa/inet.h>
#include <gtest/gtest.h>
#include <netinet/in.h>
#include <pthread.h>
#include <sched.h>
#include <sys/socket.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cstdio>
#include <cstring>
#include <functional>
#include <mutex>
#include <string>
#include <thread>
#include <tuple>
#include <utility>
#include <vector>

#include "petmoco/rt/periodic_task.hpp"
#include "petmoco/ur/rt_client.hpp"
#include "petmoco/ursim/server.hpp"
#include "support/stall_probes.hpp"

namespace {

using namespace std::chrono_literals;
using Clock = std::chrono::steady_clock;
using petmoco::ursim::ServerConfig;
using petmoco::ursim::UrSimServer;

int connectTo(std::uint16_t port) {
  const int fd = ::socket(AF_INET, SOCK_STREAM, 0);
  sockaddr_in a{};
  a.sin_family = AF_INET;
  a.sin_port = htons(port);
  a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  if (::connect(fd, reinterpret_cast<sockaddr*>(&a), sizeof a) != 0) {
    ::close(fd);
    return -1;
  }
  return fd;
}

/// Sends all of `data` (blocking) unless `stop` is set; false if the peer went away.
bool sendAll(int fd, const char* data, std::size_t n, const std::atomic<bool>& stop) {
  while (n > 0 && !stop.load()) {
    const ssize_t k = ::send(fd, data, std::min<std::size_t>(n, 65536), MSG_NOSIGNAL);
    if (k <= 0) return false;
    data += k;
    n -= static_cast<std::size_t>(k);
  }
  return true;
}

/// Packet arrival gaps seen by a well-behaved real-time client over `window`, while `attack`
/// runs in another thread (started after a short quiet lead-in, stopped after the window).
struct GapReport {
  std::vector<double> gaps_ms;
  std::size_t excluded = 0;  ///< gaps that overlapped a stall of the machine
  double stalled_ms = 0.0;   ///< total stall time the probes saw
  std::uint64_t packets = 0;
  double p99_ms = 0.0;
  double max_ms = 0.0;
  bool realtime = false;          ///< server and client ran SCHED_FIFO
  double max_cycle_cpu_ms = 0.0;  ///< the server thread's own CPU time in its longest cycle
};

GapReport measureUnderAttack(UrSimServer& server,
                             const std::function<void(const std::atomic<bool>&)>& attack,
                             std::chrono::milliseconds window = 2000ms) {
  // The client runs SCHED_FIFO as a control loop would (and the server does, see freePorts), so
  // that the gaps measure the server, not the other processes on a loaded machine.
  GapReport r;
  const bool client_rt = petmoco::rt::tryRealtimePriority(40);
  petmoco::ur::RtClientConfig cc;
  cc.port = server.rtPort();
  petmoco::ur::RtClient client(cc);
  client.connect();
  std::atomic<bool> stop{false};
  // Lead-in: the client is streaming before the attack starts.
  const auto lead_end = Clock::now() + 200ms;
  while (Clock::now() < lead_end) client.waitForState(20ms);
  r.realtime = client_rt && server.realtime();
  std::thread attacker([&] { attack(stop); });
  std::this_thread::sleep_for(100ms);  // the attack is under way
  server.resetCycleStats();
  petmoco::test::StallProbes probes;
  const std::uint64_t start_packets = client.stats().packets;
  auto last = Clock::now();
  const auto end = last + window;
  std::vector<std::tuple<Clock::time_point, Clock::time_point, std::uint64_t>> gap_ends;
  while (Clock::now() < end && client.connected()) {
    const std::uint64_t before = client.stats().packets;
    if (!client.waitForState(50ms)) {
      continue;
    }
    const auto now = Clock::now();
    const std::uint64_t got = client.stats().packets - before;
    // The first of the packets taken together closes the gap; the others arrived with it.
    gap_ends.emplace_back(last, now, got);
    last = now;
  }
  for (const auto& [from, to, got] : gap_ends) {
    if (probes.stalled(from - 1ms, to)) {
      ++r.excluded;
      continue;
    }
    r.gaps_ms.push_back(std::chrono::duration<double, std::milli>(to - from).count());
    for (std::uint64_t k = 1; k < got; ++k) r.gaps_ms.push_back(0.0);
  }
  r.stalled_ms = std::chrono::duration<double, std::milli>(probes.total()).count();
  r.packets = client.stats().packets - start_packets;
  r.max_cycle_cpu_ms = static_cast<double>(server.maxCycleCpuNs()) * 1e-6;
  stop = true;
  attacker.join();
  sched_param normal{};
  pthread_setschedparam(pthread_self(), SCHED_OTHER, &normal);
  std::vector<double> sorted = r.gaps_ms;
  std::sort(sorted.begin(), sorted.end());
  if (!sorted.empty()) {
    r.p99_ms = sorted[std::min(sorted.size() - 1, sorted.size() * 99 / 100)];
    r.max_ms = sorted.back();
  }
  return r;
}

void expectSteadyStream(const GapReport& r, const char* attack) {
  std::printf(
      "%s: p99 gap %.2f ms, max %.2f ms, %llu packets in the window%s; server cycle CPU max %.3f "
      "ms; %zu gaps left out (the machine stalled %.0f ms in all)\n",
      attack, r.p99_ms, r.max_ms, static_cast<unsigned long long>(r.packets),
      r.realtime ? " (server and client SCHED_FIFO)" : " (normal scheduling)", r.max_cycle_cpu_ms,
      r.excluded, r.stalled_ms);
  if (r.gaps_ms.size() < 150) {
    GTEST_SKIP() << attack << ": the machine stalled too often to measure the stream ("
                 << r.excluded << " of " << r.excluded + r.gaps_ms.size()
                 << " gaps overlap a stall)";
  }
  // The server's own work per cycle, independent of the machine's load: a quarter of the period
  // leaves the rest of the 8 ms for the stream whatever the client sends.
  EXPECT_LE(r.max_cycle_cpu_ms, 2.0) << attack;
  // 2 s at 125 Hz is 250 packets; allow a few lost to scheduling, not the attack.
  EXPECT_GE(r.packets, 235u) << attack;
  EXPECT_LE(r.p99_ms, 10.0) << attack << ": p99 gap " << r.p99_ms << " ms, max " << r.max_ms
                            << " ms over " << r.packets << " packets"
                            << (r.realtime ? ""
                                           : " (SCHED_FIFO not permitted: a loaded machine "
                                             "adds its own jitter)");
}

ServerConfig freePorts() {
  ServerConfig cfg;
  cfg.rt_port = 0;
  cfg.dashboard_port = 0;
  cfg.realtime_priority = 50;  // as petmoco-ursim --rt
  return cfg;
}

// The same measurement with no attack: the machine's own jitter, for comparison.
TEST(UrSimAttack, NoAttackBaseline) {
  UrSimServer server(freePorts());
  server.start();
  const GapReport r = measureUnderAttack(server, [](const std::atomic<bool>& stop) {
    while (!stop.load()) std::this_thread::sleep_for(5ms);
  });
  expectSteadyStream(r, "no attack");
}

TEST(UrSimAttack, TenMebibyteLineWithoutNewline) {
  UrSimServer server(freePorts());
  server.start();
  const GapReport r = measureUnderAttack(server, [&](const std::atomic<bool>& stop) {
    const int fd = connectTo(server.rtPort());
    ASSERT_GE(fd, 0);
    const std::string chunk(1 << 20, 'x');
    for (int k = 0; k < 10 && sendAll(fd, chunk.data(), chunk.size(), stop); ++k) {
    }
    // The line ends; a valid script follows on the same connection.
    const std::string next = "\nstopl(1.0)\n";
    sendAll(fd, next.data(), next.size(), stop);
    while (!stop.load()) std::this_thread::sleep_for(5ms);
    ::close(fd);
  });
  expectSteadyStream(r, "10 MiB line");
  // The long line was refused as such, logged with its start only, and the line after it ran
  // (the server reads a bounded amount per cycle, so the rest of the 10 MiB may still be coming).
  for (int k = 0; k < 1000; ++k) {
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
  server.start();
  const GapReport r = measureUnderAttack(server, [&](const std::atomic<bool>& stop) {
    const int fd = connectTo(server.rtPort());
    ASSERT_GE(fd, 0);
    std::string lines;
    for (int k = 0; k < 20000; ++k) {
      lines += "no_such_function(" + std::string(200, 'a') + std::to_string(k) + ")\n";
    }
    sendAll(fd, lines.data(), lines.size(), stop);
    while (!stop.load()) std::this_thread::sleep_for(5ms);
    ::close(fd);
  });
  expectSteadyStream(r, "20k bad lines");
  std::uint64_t rejected = 0;
  server.withController([&](petmoco::ursim::UrController& c) { rejected = c.scriptsRejected(); });
  EXPECT_GT(rejected, 1000u) << "the bad lines were handled";
  // At most 20 lines a second (about 2.5 s of attack) plus the "suppressed" notes.
  EXPECT_LE(log_lines.load(), 90u);
  EXPECT_LE(log_bytes.load(), 90u * 300u);
}

TEST(UrSimAttack, HundredKilobyteDashboardLines) {
  UrSimServer server(freePorts());
  server.start();
  const GapReport r = measureUnderAttack(server, [&](const std::atomic<bool>& stop) {
    const int fd = connectTo(server.dashboardPort());
    ASSERT_GE(fd, 0);
    std::thread drain([&] {  // read the replies so that the server can write them
      char buf[65536];
      while (::recv(fd, buf, sizeof buf, 0) > 0) {
      }
    });
    const std::string line = std::string(100000, 'q') + "\n";
    while (!stop.load() && sendAll(fd, line.data(), line.size(), stop)) {
    }
    ::shutdown(fd, SHUT_RDWR);
    drain.join();
    ::close(fd);
  });
  expectSteadyStream(r, "100 kB dashboard lines");
}

TEST(UrSimAttack, ThousandIdleConnections) {
  UrSimServer server(freePorts());
  server.start();
  std::atomic<int> closed_by_server{0};
  const GapReport r = measureUnderAttack(server, [&](const std::atomic<bool>& stop) {
    std::vector<int> fds;
    for (int k = 0; k < 1000 && !stop.load(); ++k) {
      const int fd = connectTo(k % 2 == 0 ? server.rtPort() : server.dashboardPort());
      if (fd >= 0) fds.push_back(fd);
    }
    while (!stop.load()) std::this_thread::sleep_for(5ms);
    // Connections over the limit were closed by the server (EOF); the others carry data.
    for (const int fd : fds) {
      char buf[4096];
      ssize_t k = 0;
      while ((k = ::recv(fd, buf, sizeof buf, MSG_DONTWAIT)) > 0) {
      }
      if (k == 0) ++closed_by_server;
      ::close(fd);
    }
  });
  expectSteadyStream(r, "1000 idle connections");
  EXPECT_GE(closed_by_server.load(), 1000 - 16 - 8) << "the server kept every idle connection";
}

TEST(UrSimAttack, ThreeSecondFlood) {
  UrSimServer server(freePorts());
  server.start();
  const GapReport r = measureUnderAttack(
      server,
      [&](const std::atomic<bool>& stop) {
        const int fd = connectTo(server.rtPort());
        ASSERT_GE(fd, 0);
        std::string junk(1 << 16, '\0');
        for (std::size_t i = 0; i < junk.size(); ++i) {
          junk[i] = static_cast<char>((i * 2654435761u) >> 13);  // includes newlines
        }
        const auto end = Clock::now() + 3s;
        while (!stop.load() && Clock::now() < end && sendAll(fd, junk.data(), junk.size(), stop)) {
        }
        ::close(fd);
      },
      2500ms);
  expectSteadyStream(r, "3 s flood");
  // The server thread stops promptly afterwards.
  const auto t0 = Clock::now();
  server.stop();
  EXPECT_LT(Clock::now() - t0, 500ms);
}

}  // namespace
