// SPDX-License-Identifier: MIT
// ursim's RTDE server (port 30004, 500 Hz) under attack: while other clients send 10 MiB without
// a valid header, junk from reconnecting clients, oversized and maximum-size packages, hold 1000
// idle connections or flood valid packages without reading, a well-behaved RTDE client (a control
// loop: one input package per data package) still gets its data package every 2 ms. The bound is
// relative to a baseline measured on the same server and client in the same run just before the
// attack, so the machine's own load (a shared 2-core machine at a load of 10-15) moves both.
#include <arpa/inet.h>
#include <gtest/gtest.h>
#include <netinet/in.h>
#include <poll.h>
#include <pthread.h>
#include <sched.h>
#include <sys/socket.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cerrno>
#include <chrono>
#include <cstdio>
#include <cstring>
#include <functional>
#include <string>
#include <thread>
#include <tuple>
#include <vector>

#include "petmoco/rt/periodic_task.hpp"
#include "petmoco/ur/rtde_client.hpp"
#include "petmoco/ur/rtde_protocol.hpp"
#include "petmoco/ur/tcp_stream.hpp"
#include "petmoco/ursim/rtde_server.hpp"
#include "petmoco/ursim/server.hpp"
#include "support/stall_probes.hpp"
#include "support/tcp_attacks.hpp"

namespace {

using namespace std::chrono_literals;
using Clock = std::chrono::steady_clock;
namespace rtde = petmoco::ur::rtde;

using petmoco::test::sendAll;

/// The controller at 500 Hz (an e-Series) with RTDE, SCHED_FIFO as petmoco-ursim --rt.
struct Rig {
  petmoco::ursim::UrSimServer server;
  petmoco::ursim::RtdeServer rtde;
  static petmoco::ursim::ServerConfig config() {
    petmoco::ursim::ServerConfig c;
    c.rt_port = 0;
    c.dashboard_port = 0;
    c.controller.period_s = 0.002;
    c.realtime_priority = 50;
    return c;
  }
  static petmoco::ursim::RtdeServerConfig rtdeConfig() {
    petmoco::ursim::RtdeServerConfig c;
    c.port = 0;
    return c;
  }
  Rig() : server(config()), rtde(rtdeConfig()) {
    rtde.listen();
    server.addService(&rtde);
    server.start();
  }
  ~Rig() { server.stop(); }
};

/// Data package gaps one window of a well-behaved RTDE client saw.
struct Window {
  std::vector<double> gaps_ms;
  std::size_t excluded = 0;  ///< gaps that overlapped a stall of the machine
  double stalled_ms = 0.0;
  std::uint64_t packages = 0;
  double seconds = 0.0;
  double p99_ms = 0.0;
  double max_ms = 0.0;
  double max_cycle_cpu_ms = 0.0;  ///< the whole server cycle's CPU time, the largest
  double rtde_work_p50_ms = 0.0;  ///< the RTDE server's work per cycle (its CPU time), median
  double rtde_work_p99_ms = 0.0;
  double rtde_work_max_ms = 0.0;
  std::uint64_t missed = 0;  ///< controller cycles without a package (from the timestamps)
  double delivered = 0.0;    ///< packages / (packages + missed)
  bool connected = true;
};

/// The client loop for `window`: wait for a data package, answer it with a command (stopl into
/// the control registers, as a loop at rest does), record the gap.
Window measure(Rig& rig, petmoco::ur::RtdeClient& client, petmoco::ur::TcpStream& stream,
               std::chrono::milliseconds window) {
  Window w;
  rig.server.resetCycleStats();
  rig.rtde.resetWorkStats();
  petmoco::test::StallProbes probes;
  const std::uint64_t start_packages = client.rtdeStats().data_packages;
  const std::uint64_t start_missed = client.stats().missed_cycles;
  std::vector<std::tuple<Clock::time_point, Clock::time_point, std::uint64_t>> ends;
  ends.reserve(4096);
  const auto t0 = Clock::now();
  auto last = t0;
  const auto end = t0 + window;
  petmoco::ur::StopL hold;
  while (Clock::now() < end && stream.isOpen()) {
    const std::uint64_t before = client.rtdeStats().data_packages;
    if (!client.waitForState(50ms)) continue;
    const auto now = Clock::now();
    ends.emplace_back(last, now, client.rtdeStats().data_packages - before);
    last = now;
    client.send(petmoco::ur::Command{hold});
  }
  w.seconds = std::chrono::duration<double>(Clock::now() - t0).count();
  w.connected = stream.isOpen();
  for (const auto& [from, to, got] : ends) {
    if (probes.stalled(from - 1ms, to)) {
      ++w.excluded;
      continue;
    }
    const double gap_ms = std::chrono::duration<double, std::milli>(to - from).count();
    w.gaps_ms.push_back(gap_ms);
    for (std::uint64_t k = 1; k < got; ++k) w.gaps_ms.push_back(0.0);  // arrived together
  }
  w.rtde_work_p50_ms = static_cast<double>(rig.rtde.cycleWorkQuantileNs(0.5)) * 1e-6;
  w.rtde_work_p99_ms = static_cast<double>(rig.rtde.cycleWorkQuantileNs(0.99)) * 1e-6;
  w.rtde_work_max_ms = static_cast<double>(rig.rtde.cycleWorkQuantileNs(1.0)) * 1e-6;
  w.stalled_ms = std::chrono::duration<double, std::milli>(probes.total()).count();
  w.packages = client.rtdeStats().data_packages - start_packages;
  w.missed = client.stats().missed_cycles - start_missed;
  w.delivered = w.packages + w.missed > 0
                    ? static_cast<double>(w.packages) / static_cast<double>(w.packages + w.missed)
                    : 0.0;
  w.max_cycle_cpu_ms = static_cast<double>(rig.server.maxCycleCpuNs()) * 1e-6;
  std::vector<double> sorted = w.gaps_ms;
  std::sort(sorted.begin(), sorted.end());
  if (!sorted.empty()) {
    w.p99_ms = sorted[std::min(sorted.size() - 1, sorted.size() * 99 / 100)];
    w.max_ms = sorted.back();
  }
  return w;
}

void print(const char* what, const Window& w) {
  std::printf(
      "%s: p99 gap %.2f ms, max %.2f ms, %llu packages in %.2f s (%llu cycles missed), RTDE "
      "work per cycle p50 %.2f / p99 %.2f / max %.2f ms (server cycle CPU max %.3f ms), %zu gaps "
      "left out (the machine stalled %.0f ms)\n",
      what, w.p99_ms, w.max_ms, static_cast<unsigned long long>(w.packages), w.seconds,
      static_cast<unsigned long long>(w.missed), w.rtde_work_p50_ms, w.rtde_work_p99_ms,
      w.rtde_work_max_ms, w.max_cycle_cpu_ms, w.excluded, w.stalled_ms);
}

/// A baseline window, then the attack (in another thread, after a short lead-in) and a window
/// under it; the stream under attack must keep the baseline's period.
void expectSteadyUnderAttack(const char* attack,
                             const std::function<void(Rig&, const std::atomic<bool>&)>& body) {
  Rig rig;
  const bool client_rt = petmoco::rt::tryRealtimePriority(40);
  petmoco::ur::TcpStream stream;
  stream.connect("127.0.0.1", rig.rtde.port(), 2000ms);
  petmoco::ur::RtdeClientConfig cc;
  cc.frequency_hz = 500.0;
  petmoco::ur::RtdeClient client(stream, cc);
  ASSERT_NO_THROW(client.setup());
  (void)measure(rig, client, stream, 200ms);  // streaming before anything is measured
  const Window base = measure(rig, client, stream, 1000ms);
  std::atomic<bool> stop{false};
  std::thread attacker([&] { body(rig, stop); });
  std::this_thread::sleep_for(100ms);  // under way
  const Window hit = measure(rig, client, stream, 1500ms);
  stop = true;
  attacker.join();
  sched_param normal{};
  pthread_setschedparam(pthread_self(), SCHED_OTHER, &normal);
  const bool rt = client_rt && rig.server.realtime();
  std::printf("%s (%s):\n", attack,
              rt ? "server and client SCHED_FIFO" : "normal scheduling: the load adds jitter");
  print("  baseline", base);
  print("  attack  ", hit);
  ASSERT_TRUE(hit.connected) << attack << ": the well-behaved client lost its connection";
  if (base.gaps_ms.size() < 200 || hit.gaps_ms.size() < 300) {
    GTEST_SKIP() << attack << ": the machine stalled too often to measure the stream ("
                 << base.excluded << " and " << hit.excluded << " gaps overlap a stall)";
  }
  // Every controller cycle's package (missed ones show as steps of the timestamp; the server
  // catches up after a short stall of the machine): the attack loses at most 10 % more.
  EXPECT_GE(hit.delivered, base.delivered - 0.1) << attack;
  // The period: the p99 gap grows by at most one period (2 ms) over the baseline's.
  EXPECT_LE(hit.p99_ms, std::max(base.p99_ms, 2.0) + 2.0)
      << attack << ": p99 gap " << hit.p99_ms << " ms against " << base.p99_ms
      << " ms without the attack";
  // The RTDE server's own work per cycle (its thread's CPU time): the median at most a quarter
  // of the 2 ms period. Its tail is printed, not bounded: on a virtual machine a thread's CPU
  // clock also runs while the machine itself is stalled (stolen time), and single cycles of
  // 1-90 ms "CPU" showed under attacks whose median cycle cost under 0.4 ms, with no gap in the
  // stream to the well-behaved client.
  EXPECT_LE(hit.rtde_work_p50_ms, 0.5) << attack;
}

std::vector<std::uint8_t> junk(std::size_t n, std::uint32_t seed) {
  std::vector<std::uint8_t> b(n);
  std::uint32_t x = seed;
  for (auto& v : b) {
    x = x * 1664525u + 1013904223u;
    v = static_cast<std::uint8_t>(x >> 24);
  }
  return b;
}

TEST(RtdeUrSimAttack, TenMebibytesWithoutAValidHeader) {
  std::atomic<std::uint64_t> sent{0};
  expectSteadyUnderAttack("10 MiB without a header", [&](Rig& rig, const std::atomic<bool>& stop) {
    // "xx..." reads as a size of 30840 (> 4096): the server drops the client at its first
    // bytes; the attacker reconnects and goes on until 10 MiB went out.
    const std::vector<std::uint8_t> chunk(1 << 20, 'x');
    while (!stop.load() && sent.load() < (10u << 20)) {
      const int fd = petmoco::test::connectLoopback(rig.rtde.port());
      if (fd < 0) continue;
      if (sendAll(fd, chunk.data(), chunk.size(), stop)) sent += chunk.size();
      ::close(fd);
    }
    while (!stop.load()) std::this_thread::sleep_for(5ms);
  });
}

TEST(RtdeUrSimAttack, JunkFromReconnectingClients) {
  expectSteadyUnderAttack("junk bytes, reconnecting", [](Rig& rig, const std::atomic<bool>& stop) {
    std::uint32_t seed = 1;
    while (!stop.load()) {
      const int fd = petmoco::test::connectLoopback(rig.rtde.port());
      if (fd < 0) continue;
      const std::vector<std::uint8_t> b = junk(65536, seed++);
      sendAll(fd, b.data(), b.size(), stop);
      ::close(fd);
    }
  });
}

TEST(RtdeUrSimAttack, OversizedAndMaximumSizePackages) {
  expectSteadyUnderAttack("oversized packages", [](Rig& rig, const std::atomic<bool>& stop) {
    // One client: a valid 'V', then setup packages of the largest sizes, never reading the
    // replies: 4096 bytes (the protocol's maximum; its names exceed what a setup may hold) and
    // 2 KiB of names (the most a setup may hold, each name looked up). Another: headers
    // claiming 65535 bytes.
    std::string names;
    while (names.size() + 17 <= rtde::kMaxNamesBytes) names += "actual_TCP_force,";
    names.pop_back();
    std::vector<std::uint8_t> setup(rtde::kMaxPackageSize);
    const std::size_t n = rtde::encodeSetupOutputs(setup.data(), setup.size(), 500.0, names);
    ASSERT_GT(n, 2000u);
    std::vector<std::uint8_t> largest(rtde::kMaxPackageSize, ',');
    largest[0] = static_cast<std::uint8_t>(rtde::kMaxPackageSize >> 8);
    largest[1] = static_cast<std::uint8_t>(rtde::kMaxPackageSize & 0xFF);
    largest[2] = 'O';
    const std::uint8_t hz500[8] = {0x40, 0x7F, 0x40, 0, 0, 0, 0, 0};  // 500.0, big-endian
    std::copy(hz500, hz500 + 8, largest.begin() + 3);
    std::vector<std::uint8_t> v(8);
    const std::size_t vn = rtde::encodeRequestProtocolVersion(v.data(), v.size(), 2);
    std::vector<std::uint8_t> flood;
    for (int k = 0; k < 32; ++k) {
      flood.insert(flood.end(), setup.begin(), setup.begin() + static_cast<long>(n));
      flood.insert(flood.end(), largest.begin(), largest.end());
    }
    const std::uint8_t oversized[] = {0xFF, 0xFF, 'U', 1, 2, 3, 4, 5};
    while (!stop.load()) {
      const int fd = petmoco::test::connectLoopback(rig.rtde.port());
      const int fd2 = petmoco::test::connectLoopback(rig.rtde.port());
      if (fd2 >= 0) {
        sendAll(fd2, oversized, sizeof oversized, stop);
        ::close(fd2);
      }
      if (fd < 0) continue;
      bool ok = sendAll(fd, v.data(), vn, stop);
      while (ok && !stop.load()) ok = sendAll(fd, flood.data(), flood.size(), stop);
      ::close(fd);
    }
  });
}

TEST(RtdeUrSimAttack, ThousandIdleConnections) {
  std::atomic<int> closed_by_server{0};
  std::atomic<int> opened{0};
  expectSteadyUnderAttack("1000 idle connections", [&](Rig& rig, const std::atomic<bool>& stop) {
    std::vector<int> fds;
    for (int k = 0; k < 1000 && !stop.load(); ++k) {
      const int fd = petmoco::test::connectLoopback(rig.rtde.port());
      if (fd >= 0) fds.push_back(fd);
    }
    opened = static_cast<int>(fds.size());
    while (!stop.load()) std::this_thread::sleep_for(5ms);
    for (const int fd : fds) {
      std::uint8_t buf[4096];
      ssize_t k = 0;
      while ((k = ::recv(fd, buf, sizeof buf, MSG_DONTWAIT)) > 0) {
      }
      if (k == 0) ++closed_by_server;
      ::close(fd);
    }
  });
  // Every connection was taken at once (a listen backlog of 8 made connect wait for SYN
  // retries: 12 of 1000 in 1.6 s), up to 8 clients kept (the well-behaved one among them), the
  // others closed by the server.
  EXPECT_GE(opened.load(), 990);
  EXPECT_GE(closed_by_server.load(), opened.load() - 7);
}

TEST(RtdeUrSimAttack, FloodOfValidPackagesWithoutReading) {
  expectSteadyUnderAttack("flood of valid packages", [](Rig& rig, const std::atomic<bool>& stop) {
    // Protocol requests and input packages of its own recipe as fast as TCP takes them, never
    // reading: each request queues a reply until the server drops the client (1 MiB unread),
    // then again on a new connection.
    std::vector<std::uint8_t> buf(rtde::kMaxPackageSize);
    std::vector<std::uint8_t> hello;
    auto add = [&](std::size_t n) { hello.insert(hello.end(), buf.begin(), buf.begin() + n); };
    add(rtde::encodeRequestProtocolVersion(buf.data(), buf.size(), 2));
    add(rtde::encodeSetupInputs(buf.data(), buf.size(), "input_double_register_0"));
    std::vector<std::uint8_t> flood;
    for (int k = 0; k < 4096; ++k) {
      const std::size_t a = rtde::encodeRequestProtocolVersion(buf.data(), buf.size(), 2);
      flood.insert(flood.end(), buf.begin(), buf.begin() + a);
      // 'U' for recipe 1: one double.
      const std::uint8_t u[] = {0, 12, 'U', 1, 0x3F, 0xF0, 0, 0, 0, 0, 0, 0};
      flood.insert(flood.end(), u, u + sizeof u);
    }
    while (!stop.load()) {
      const int fd = petmoco::test::connectLoopback(rig.rtde.port());
      if (fd < 0) continue;
      bool ok = sendAll(fd, hello.data(), hello.size(), stop);
      for (auto t = Clock::now(); ok && !stop.load() && Clock::now() - t < 3s;) {
        ok = sendAll(fd, flood.data(), flood.size(), stop);
      }
      ::close(fd);
    }
  });
}

}  // namespace
