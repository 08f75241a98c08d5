// SPDX-License-Identifier: MIT
// Test and bench helper: the arrival gaps of a periodic packet stream as a well-behaved client
// sees it, optionally while an attack runs in another thread, leaving out the gaps that overlap a
// stall of the machine itself (StallProbes). Used by the ursim attack tests and benchmark for any
// stream (the real-time port, RTDE): the caller says how to wait for the next packet.
#pragma once

#include <pthread.h>
#include <sched.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cstdint>
#include <functional>
#include <thread>
#include <tuple>
#include <vector>

#include "petmoco/rt/periodic_task.hpp"
#include "petmoco/ur/connection.hpp"
#include "support/stall_probes.hpp"

namespace petmoco::test {

/// What a client saw of a stream over one measuring window.
struct StreamGaps {
  /// Gaps between arrivals (ms) that do not overlap a stall of the machine; packets that arrived
  /// together with the one closing a gap count as gaps of 0.
  std::vector<double> gaps_ms;
  std::size_t excluded = 0;   ///< gaps left out because they overlap a stall of the machine
  double stalled_ms = 0.0;    ///< total stall time the probes saw in the window
  std::uint64_t packets = 0;  ///< packets received in the window
  double p50_ms = 0.0, p99_ms = 0.0, max_ms = 0.0;  ///< over gaps_ms
  double max_any_ms = 0.0;  ///< the longest gap, stalls of the machine included
  bool lost = false;        ///< the stream ended (the client lost its connection) in the window
};

/// Waits up to `timeout` for the stream's next packets; returns how many arrived (0: none) and
/// sets `connected` to false once the stream has ended.
using ReceivePackets =
    std::function<std::uint64_t(std::chrono::milliseconds timeout, bool& connected)>;
/// An attack: runs (in its own thread) until `stop` is set.
using Attack = std::function<void(const std::atomic<bool>& stop)>;

/// The packets of a robot connection (the real-time or the RTDE client) as ReceivePackets: a
/// disconnect ends the stream.
inline ReceivePackets packetsOf(ur::RobotConnection& connection) {
  return [&connection](std::chrono::milliseconds timeout, bool& connected) {
    const ur::ConnectionStats before = connection.stats();
    connection.waitForState(timeout);
    connected = connection.stats().disconnects == before.disconnects;
    return connection.stats().packets - before.packets;
  };
}

/// The calling thread runs SCHED_FIFO at `priority` (if permitted), as a control loop would, until
/// the scope ends: the gaps then measure the server, not the other processes of a loaded machine.
class RealtimeScope {
 public:
  explicit RealtimeScope(int priority) : active_(rt::tryRealtimePriority(priority)) {}
  ~RealtimeScope() {
    sched_param normal{};
    pthread_setschedparam(pthread_self(), SCHED_OTHER, &normal);
  }
  RealtimeScope(const RealtimeScope&) = delete;
  RealtimeScope& operator=(const RealtimeScope&) = delete;
  bool active() const noexcept { return active_; }

 private:
  bool active_;
};

/// The stream's gaps over `window`, measured with `receive`.
inline StreamGaps measureStreamGaps(const ReceivePackets& receive,
                                    std::chrono::milliseconds window) {
  using Clock = std::chrono::steady_clock;
  StreamGaps r;
  StallProbes probes;
  auto last = Clock::now();
  const auto end = last + window;
  std::vector<std::tuple<Clock::time_point, Clock::time_point, std::uint64_t>> arrivals;
  bool connected = true;
  while (Clock::now() < end && connected) {
    const std::uint64_t got = receive(std::chrono::milliseconds(50), connected);
    if (got == 0) continue;
    const auto now = Clock::now();
    arrivals.emplace_back(last, now, got);
    last = now;
  }
  // A stream that stops for the rest of the window ends in one long gap too.
  if (!arrivals.empty() || !connected) {
    const auto now = Clock::now();
    if (now - last > std::chrono::milliseconds(50)) arrivals.emplace_back(last, now, 0);
  }
  r.lost = !connected;
  for (const auto& [from, to, got] : arrivals) {
    const double gap = std::chrono::duration<double, std::milli>(to - from).count();
    r.max_any_ms = std::max(r.max_any_ms, gap);
    r.packets += got;
    if (probes.stalled(from - std::chrono::milliseconds(1), to)) {
      ++r.excluded;
      continue;
    }
    r.gaps_ms.push_back(gap);
    for (std::uint64_t k = 1; k < got; ++k) r.gaps_ms.push_back(0.0);
  }
  r.stalled_ms = std::chrono::duration<double, std::milli>(probes.total()).count();
  std::vector<double> sorted = r.gaps_ms;
  std::sort(sorted.begin(), sorted.end());
  if (!sorted.empty()) {
    const auto at = [&](std::size_t percent) {
      return sorted[std::min(sorted.size() - 1, sorted.size() * percent / 100)];
    };
    r.p50_ms = at(50);
    r.p99_ms = at(99);
    r.max_ms = sorted.back();
  }
  return r;
}

/// Runs `attack` in a thread; after `settle` (the attack is under way) calls `at_start` (e.g. to
/// reset a server's statistics) and measures the stream over `window`; then stops the attack and
/// waits for its thread.
inline StreamGaps measureUnderAttack(
    const ReceivePackets& receive, const Attack& attack, std::chrono::milliseconds window,
    const std::function<void()>& at_start = {},
    std::chrono::milliseconds settle = std::chrono::milliseconds(100)) {
  std::atomic<bool> stop{false};
  std::thread attacker([&] {
    // An attacker is another process at normal priority: not the SCHED_FIFO of a measuring
    // client whose thread it was started from (a thread inherits its creator's policy), which
    // would let it hold a CPU against the client.
    sched_param normal{};
    pthread_setschedparam(pthread_self(), SCHED_OTHER, &normal);
    attack(stop);
  });
  std::this_thread::sleep_for(settle);
  if (at_start) at_start();
  StreamGaps r = measureStreamGaps(receive, window);
  stop = true;
  attacker.join();
  return r;
}

}  // namespace petmoco::test
