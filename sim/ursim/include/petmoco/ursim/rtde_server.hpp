// SPDX-License-Identifier: MIT
// RtdeServer: the controller's RTDE port (30004) on TCP, one RtdeSession per client, run every
// controller cycle by UrSimServer (a CycleService).
#pragma once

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
};

}  // namespace petmoco::ursim
