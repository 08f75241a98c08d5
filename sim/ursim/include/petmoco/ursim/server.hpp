// SPDX-License-Identifier: MIT
// UrSimServer: the controller on TCP (real-time port and dashboard), paced to wall time, faults.
#pragma once

#include <atomic>
#include <cstdint>
#include <functional>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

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

struct ServerConfig {
  std::string bind_address = "127.0.0.1";  ///< Loopback by default.
  std::uint16_t rt_port = 30003;           ///< 0 = an ephemeral port (see rtPort()).
  std::uint16_t dashboard_port = 29999;    ///< 0 = ephemeral.
  ControllerConfig controller{};
  Faults faults{};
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

  /// Adds a service run every cycle (before start(); it must outlive the server's thread).
  void addService(CycleService* service) { services_.push_back(service); }

  /// Runs `fn` on the controller under the server's lock (inject stops, read state).
  void withController(const std::function<void(UrController&)>& fn);

 private:
  struct Client;
  void loop();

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
  std::thread thread_;
  std::vector<CycleService*> services_;
};

}  // namespace petmoco::ursim
