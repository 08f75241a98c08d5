// SPDX-License-Identifier: MIT
// UrSimServer: the controller on TCP (real-time port and dashboard), paced to wall time, faults.
#pragma once

#include <atomic>
#include <cstdint>
#include <functional>
#include <memory>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include "petmoco/rt/loop_stats.hpp"
#include "petmoco/ursim/controller.hpp"

namespace petmoco::ursim {

/// Transport faults, each per real-time client and counted in packets sent to it (0 = off).
struct Faults {
  std::uint32_t drop_every = 0;  ///< Skip every n-th packet (the controller time jumps).
  std::uint32_t late_every = 0;  ///< Hold every n-th packet (and what follows) for late_s.
  double late_s = 0.020;
  bool split = false;                  ///< Send each packet in three writes (1 byte, half, rest).
  bool coalesce = false;               ///< Send packets in pairs with one write.
  std::uint32_t garbage_every = 0;     ///< Put 7 garbage bytes before every n-th packet.
  std::uint64_t disconnect_after = 0;  ///< Close the client after this many packets.
};

/// Bounds on what one client can make the server do, so that no client (a 10 MiB line, a flood,
/// thousands of connections or bad lines) delays the 125 Hz stream to the others
/// (docs/safety.md, "ursim under attack").
struct ServerLimits {
  std::size_t max_rt_clients = 16;        ///< Further real-time connections are closed at once.
  std::size_t max_dashboard_clients = 8;  ///< Further dashboard connections are closed at once.
  std::size_t max_line_bytes = 4096;      ///< Longer lines are dropped (and reported once).
  std::size_t max_lines_per_cycle = 16;   ///< Lines handled per client per cycle.
  std::size_t max_read_bytes_per_cycle = 65536;  ///< Bytes read per client per cycle.
  std::size_t max_input_buffer = 65536;  ///< Unhandled input kept per client (TCP holds more).
  /// Connections taken from each listen queue a cycle (accepting and closing 128 a cycle cost
  /// 1.8 ms of the 8 ms period on a loaded VM; the listen queue holds the rest).
  std::size_t max_accepts_per_cycle = 16;
  std::size_t max_output_buffer = 1u << 20;  ///< A client that stops reading is closed.
};

struct ServerConfig {
  std::string bind_address = "127.0.0.1";  ///< Loopback by default.
  std::uint16_t rt_port = 30003;           ///< 0 = an ephemeral port (see rtPort()).
  std::uint16_t dashboard_port = 29999;    ///< 0 = ephemeral.
  ControllerConfig controller{};
  Faults faults{};
  ServerLimits limits{};
  /// SCHED_FIFO priority of the server thread (0: normal scheduling). A real controller runs its
  /// 125 Hz loop in real time; on a loaded host this keeps the stream's period (if permitted).
  int realtime_priority = 0;
};

/// Work the server does every cycle under its lock, beside the real-time port (e.g. RTDE).
class CycleService {
 public:
  virtual ~CycleService() = default;
  /// Before the controller steps: accept clients, read their input.
  virtual void beforeStep(UrController& controller) = 0;
  /// After the step: send what the cycle produced.
  virtual void afterStep(UrController& controller) = 0;
};

/// Owns a UrController and a thread that steps it at its period against the steady clock, sends
/// one packet per cycle to every client on the real-time port, runs the script lines they send
/// and answers the dashboard.
class UrSimServer {
 public:
  explicit UrSimServer(ServerConfig config);
  ~UrSimServer();
  UrSimServer(const UrSimServer&) = delete;
  UrSimServer& operator=(const UrSimServer&) = delete;

  /// Binds both ports and starts the thread. @throws NetworkError if a port cannot be bound.
  void start();
  void stop() noexcept;

  std::uint16_t rtPort() const noexcept { return rt_port_; }
  std::uint16_t dashboardPort() const noexcept { return dashboard_port_; }
  std::uint64_t packetsSent() const noexcept { return packets_sent_.load(); }
  std::uint64_t clientsAccepted() const noexcept { return clients_accepted_.load(); }
  /// Largest CPU time (ns, the server thread's own clock: preemption by other processes is not
  /// counted) that one cycle's work took since the last resetCycleStats().
  std::int64_t maxCycleCpuNs() const noexcept { return max_cycle_cpu_ns_.load(); }
  /// The `q` quantile (0..1) of that CPU time over the cycles since the last resetCycleStats().
  /// Unlike the largest, it holds on a virtual machine, whose stalls (stolen time) a thread's CPU
  /// clock counts too (a single cycle of 1-90 ms with no work).
  std::int64_t cycleCpuQuantileNs(double q);
  void resetCycleStats();
  /// Connections closed at once because the client limit was reached.
  std::uint64_t clientsRefused() const noexcept { return clients_refused_.load(); }
  /// Input lines dropped for exceeding ServerLimits::max_line_bytes.
  std::uint64_t linesTooLong() const noexcept { return lines_too_long_.load(); }
  /// True once the server thread runs SCHED_FIFO (realtime_priority > 0 and permitted).
  bool realtime() const noexcept { return realtime_.load(); }
  /// Cycles whose work (I/O, step, packets) took longer than the period.
  std::uint64_t overruns() const noexcept { return overruns_.load(); }

  /// Adds a service run every cycle (before start(); it must outlive the server's thread).
  void addService(CycleService* service) { services_.push_back(service); }

  /// Runs `fn` on the controller under the server's lock (inject stops, read state).
  void withController(const std::function<void(UrController&)>& fn);

 private:
  struct Client;
  void loop();
  void acceptClients(int listen_fd, bool dashboard, std::vector<std::unique_ptr<Client>>& clients);
  void readInput(Client& client);
  void handleLines(Client& client);

  ServerConfig config_;
  UrController controller_;
  std::mutex mutex_;
  int rt_listen_ = -1;
  int dash_listen_ = -1;
  std::uint16_t rt_port_ = 0;
  std::uint16_t dashboard_port_ = 0;
  std::atomic<bool> running_{false};
  std::atomic<std::uint64_t> packets_sent_{0};
  std::atomic<std::uint64_t> clients_accepted_{0};
  std::atomic<std::int64_t> max_cycle_cpu_ns_{0};
  rt::DurationHistogram cycle_cpu_;  ///< under mutex_
  std::atomic<std::uint64_t> clients_refused_{0};
  std::atomic<std::uint64_t> lines_too_long_{0};
  std::atomic<std::uint64_t> overruns_{0};
  std::atomic<bool> realtime_{false};
  std::thread thread_;
  std::vector<CycleService*> services_;
};

}  // namespace petmoco::ursim
