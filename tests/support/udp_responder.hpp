// SPDX-License-Identifier: MIT
// A datagram handler on a UDP socket, served by a thread (no root, no NIC): UdpServer serves any
// net::DatagramHandler (the benchmarks' feedback board), UdpResponder a TestBoard.
#pragma once

#include <arpa/inet.h>
#include <netinet/in.h>
#include <poll.h>
#include <sys/socket.h>
#include <unistd.h>

#include <atomic>
#include <thread>
#include <vector>

#include "petmoco/error.hpp"
#include "petmoco/net/transport.hpp"
#include "support/test_board.hpp"

namespace petmoco::test {

// Serves `handler` on a UDP socket bound to `bind_ip` (an ephemeral port): replies with sendto()
// to whoever sent the request. The handler must outlive the server.
class UdpServer {
 public:
  UdpServer(net::DatagramHandler& handler, std::uint32_t bind_ip) : handler_(handler) {
    fd_ = ::socket(AF_INET, SOCK_DGRAM, 0);
    sockaddr_in a{};
    a.sin_family = AF_INET;
    a.sin_addr.s_addr = htonl(bind_ip);
    a.sin_port = 0;
    if (fd_ < 0 || ::bind(fd_, reinterpret_cast<sockaddr*>(&a), sizeof(a)) != 0) {
      if (fd_ >= 0) ::close(fd_);
      throw NetworkError("responder bind failed");
    }
    socklen_t len = sizeof(a);
    ::getsockname(fd_, reinterpret_cast<sockaddr*>(&a), &len);
    port_ = ntohs(a.sin_port);
    thread_ = std::thread([this] { loop(); });
  }
  UdpServer(const UdpServer&) = delete;
  UdpServer& operator=(const UdpServer&) = delete;
  ~UdpServer() {
    stop_ = true;
    thread_.join();
    ::close(fd_);
  }
  std::uint16_t port() const { return port_; }
  std::atomic<int> handled{0};             // requests handed to the handler
  std::atomic<bool> oversize_next{false};  // the next reply is sent 3000 bytes long

 private:
  void loop() {
    std::vector<std::uint8_t> in(4096), out(4096);
    while (!stop_) {
      pollfd p{fd_, POLLIN, 0};
      if (::poll(&p, 1, 5) <= 0) continue;
      sockaddr_in from{};
      socklen_t len = sizeof(from);
      const ssize_t n =
          ::recvfrom(fd_, in.data(), in.size(), 0, reinterpret_cast<sockaddr*>(&from), &len);
      if (n <= 0) continue;
      net::ReplyBuffer reply{out.data(), out.size(), 0};
      handler_.handle(in.data(), static_cast<std::size_t>(n), net::Destination::kUnicast, reply);
      ++handled;
      if (oversize_next.exchange(false)) reply.size = 3000;  // longer than any valid reply
      if (reply.size > 0) {
        ::sendto(fd_, out.data(), reply.size, 0, reinterpret_cast<sockaddr*>(&from), len);
      }
    }
  }
  net::DatagramHandler& handler_;
  int fd_ = -1;
  std::uint16_t port_ = 0;
  std::atomic<bool> stop_{false};
  std::thread thread_;
};

// The board a UdpResponder serves, a base so that it is built before the server's thread starts.
struct UdpResponderBoard {
  TestBoard board;
};

// A TestBoard on a UDP socket.
class UdpResponder : private UdpResponderBoard, public UdpServer {
 public:
  explicit UdpResponder(std::uint32_t bind_ip) : UdpServer(board, bind_ip) {}
  using UdpResponderBoard::board;
};

}  // namespace petmoco::test
