// SPDX-License-Identifier: MIT
// UDP transport to a board: one non-blocking socket, SO_BROADCAST, ppoll-based receive timeouts.
#pragma once

#include <cstdint>
#include <string>

#include "petmoco/net/transport.hpp"

namespace petmoco::net {

struct UdpConfig {
  std::string server_ip = "169.254.0.100";  ///< the board (the dVRK default)
  std::uint16_t server_port = proto::kUdpPort;
  /// Broadcast address; empty = derived from server_ip as the dVRK host does
  /// (proto::dvrkBroadcastAddress: 127.0.0.1 -> 127.255.255.255, 169.254.0.100 -> 169.254.255.255).
  std::string broadcast_ip;
  std::string local_ip =
      "0.0.0.0";                 ///< address to bind (the stock host does not bind: any, port 0)
  std::uint16_t local_port = 0;  ///< 0 = ephemeral
};

/// Parses a dotted IPv4 address into host byte order; false if it is not one.
bool parseIpv4(const std::string& text, std::uint32_t& ip) noexcept;
/// Formats a host-order IPv4 address as dotted quad.
std::string formatIpv4(std::uint32_t ip);

class UdpTransport final : public Transport {
 public:
  /// Opens and binds the socket.
  /// @throws ConfigError if an address does not parse; NetworkError if the socket cannot be set up.
  explicit UdpTransport(const UdpConfig& config);
  ~UdpTransport() override;
  UdpTransport(const UdpTransport&) = delete;
  UdpTransport& operator=(const UdpTransport&) = delete;

  bool send(const std::uint8_t* data, std::size_t size, Destination dest) noexcept override;
  RecvResult receive(std::uint8_t* buffer, std::size_t capacity,
                     std::chrono::nanoseconds timeout) noexcept override;

  Endpoint localEndpoint() const noexcept { return local_; }
  Endpoint serverEndpoint() const noexcept { return server_; }
  Endpoint broadcastEndpoint() const noexcept { return broadcast_; }
  int fd() const noexcept { return fd_; }
  std::uint64_t sendErrors() const noexcept { return send_errors_; }
  std::uint64_t receiveErrors() const noexcept { return receive_errors_; }

 private:
  int fd_ = -1;
  Endpoint local_;
  Endpoint server_;
  Endpoint broadcast_;
  std::uint64_t send_errors_ = 0;
  std::uint64_t receive_errors_ = 0;
};

}  // namespace petmoco::net
