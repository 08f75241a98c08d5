// SPDX-License-Identifier: MIT
// RtdeServer: the controller's RTDE port (30004) on TCP, one RtdeSession per client, run every
// controller cycle by UrSimServer (a CycleService).
#pragma once

#include <array>
#include <atomic>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "petmoco/ursim/rtde_session.hpp"
#include "petmoco/ursim/server.hpp"

namespace petmoco::ursim {

struct RtdeServerConfig {
  std::string bind_address = "127.0.0.1";
  std::uint16_t port = 30004;         ///< 0 = an ephemeral port (see port()).
  std::size_t max_clients = 8;        ///< Further connections are closed at once.
  std::size_t max_output = 1u << 20;  ///< A client that stops reading is closed.
  /// Work per client and cycle (RtdeSession::process units: a package 1, a setup 16); the rest
  /// waits in the session and the kernel, which slows the sender. A control loop needs 1-2.
  std::size_t max_work_per_cycle = 64;
};

class RtdeServer final : public CycleService {
 public:
  explicit RtdeServer(RtdeServerConfig config);
  ~RtdeServer() override;
  RtdeServer(const RtdeServer&) = delete;
  RtdeServer& operator=(const RtdeServer&) = delete;

  /// Binds the port. @throws NetworkError.
  void listen();
  std::uint16_t port() const noexcept { return port_; }

  void beforeStep(UrController& controller) override;
  void afterStep(UrController& controller) override;

  std::uint64_t clientsAccepted() const noexcept { return accepted_.load(); }
  std::uint64_t clientsRefused() const noexcept { return refused_.load(); }
  std::uint64_t dataPackagesSent() const noexcept { return packages_.load(); }

  /// The RTDE work of each cycle (beforeStep + afterStep, the server thread's own CPU time, so
  /// preemption by other processes is not counted) since resetWorkStats(): the `q` quantile
  /// (0..1) in ns, in 10 us bins (the last bin holds everything from 10 ms up), and the count.
  std::int64_t cycleWorkQuantileNs(double q) const noexcept;
  std::uint64_t cyclesMeasured() const noexcept;
  void resetWorkStats() noexcept;

 private:
  struct Client;
  RtdeServerConfig config_;
  int listen_fd_ = -1;
  std::uint16_t port_ = 0;
  RtdeInputOwnership ownership_;
  std::vector<std::unique_ptr<Client>> clients_;
  std::atomic<std::uint64_t> accepted_{0};
  std::atomic<std::uint64_t> refused_{0};
  std::atomic<std::uint64_t> packages_{0};
  static constexpr std::size_t kWorkBins = 1001;
  static constexpr std::int64_t kWorkBinNs = 10'000;
  std::array<std::atomic<std::uint64_t>, kWorkBins> work_{};
  std::int64_t cycle_cpu_ns_ = 0;  ///< This cycle's work so far (the server thread only).
};

}  // namespace petmoco::ursim
