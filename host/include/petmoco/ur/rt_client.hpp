// SPDX-License-Identifier: MIT
// Real-time interface (port 30003) client over TCP: non-blocking socket, poll, framing, commands.
#pragma once

#include <array>
#include <chrono>
#include <cstdint>
#include <string>

#include "petmoco/ur/connection.hpp"

namespace petmoco::ur {

struct RtClientConfig {
  std::string host = "127.0.0.1";  ///< IPv4 address or name (resolved at connect).
  std::uint16_t port = 30003;
  RtVersion expected_version = RtVersion::kUnknown;  ///< kUnknown: detect from the first packet.
  double period_s = 0.0;  ///< Controller period for missed cycles; 0 = the version's nominal.
  std::chrono::milliseconds connect_timeout{2000};
  CommandLimits limits{};
  FormatOptions format{};
};

/// The socket RobotConnection. connect() is set-up (may throw); waitForState() and send() are the
/// per-cycle path (no allocation, no exceptions). A lost connection is reported by connected()
/// and counted in stats().disconnects; reconnect() re-opens it.
class RtClient final : public RobotConnection {
 public:
  explicit RtClient(RtClientConfig config);
  ~RtClient() override;
  RtClient(const RtClient&) = delete;
  RtClient& operator=(const RtClient&) = delete;

  /// Opens the TCP connection (TCP_NODELAY, non-blocking).
  /// @throws NetworkError if the host does not resolve or the connection is refused.
  /// @throws TimeoutError if it is not established within config.connect_timeout.
  void connect();
  /// close() then connect(); the framer forgets partial bytes. @throws as connect().
  void reconnect();
  void close() noexcept;
  bool connected() const noexcept { return fd_ >= 0; }

  bool waitForState(std::chrono::microseconds timeout) noexcept override;
  const RobotState& latest() const noexcept override { return stream_.latest(); }
  bool hasState() const noexcept override { return stream_.hasState(); }
  bool send(const Command& command) noexcept override;
  /// Sends one raw line (must end in '\n'); for tools and tests.
  bool sendRaw(const char* line, std::size_t length) noexcept;
  const ConnectionStats& stats() const noexcept override { return stats_; }
  const RtClientConfig& config() const noexcept { return config_; }
  /// The last line send() formatted (NUL-terminated).
  const char* lastLine() const noexcept { return line_.data(); }

 private:
  void lost() noexcept;
  bool flush() noexcept;

  RtClientConfig config_;
  int fd_ = -1;
  RtStream stream_;
  ConnectionStats stats_{};
  std::array<char, 512> line_{};
  std::array<char, 2048> pending_{};
  std::size_t pending_len_ = 0;
};

}  // namespace petmoco::ur
