// SPDX-License-Identifier: MIT
// Test helpers: petmoco-vboard as a child process on an ephemeral port, and a plain UDP socket.
#pragma once

#include <arpa/inet.h>
#include <netinet/in.h>
#include <poll.h>
#include <signal.h>
#include <sys/socket.h>
#include <unistd.h>

#include <cstdint>
#include <string>
#include <vector>

#include "support/child_process.hpp"

namespace petmoco::test {

/// petmoco-vboard started with `args` (plus --port 0), its stdout and stderr captured.
class VboardProcess {
 public:
  explicit VboardProcess(const std::vector<std::string>& args, bool ephemeral_port = true)
      : child_(command(args, ephemeral_port)) {}

  /// Waits for the "listening on IP:PORT" line; returns the port, or 0 if it never came.
  std::uint16_t waitReady(double timeout_s = 20.0) {
    if (!child_.waitFor("listening on ", timeout_s)) return 0;
    const std::string& out = child_.out();
    const auto colon = out.find(':', out.find("listening on "));
    return static_cast<std::uint16_t>(std::stoi(out.substr(colon + 1)));
  }

  /// Sends SIGINT (if `interrupt`), waits for the exit and returns the exit code (-1 on a signal).
  int finish(bool interrupt = true, double timeout_s = 30.0) {
    return child_.finish(interrupt ? SIGINT : 0, timeout_s);
  }

  const std::string& out() const { return child_.out(); }
  const std::string& err() const { return child_.err(); }

 private:
  static std::vector<std::string> command(const std::vector<std::string>& args,
                                          bool ephemeral_port) {
    std::vector<std::string> all{PETMOCO_VBOARD_EXE};
    if (ephemeral_port) {
      all.push_back("--port");
      all.push_back("0");
    }
    all.insert(all.end(), args.begin(), args.end());
    return all;
  }

  ChildProcess child_;
};

/// An unbound-looking UDP client socket (bound to an ephemeral port on any address, as the stock
/// host's socket is after its first send) with SO_BROADCAST.
class UdpSocket {
 public:
  UdpSocket() {
    fd_ = ::socket(AF_INET, SOCK_DGRAM | SOCK_CLOEXEC, 0);
    const int on = 1;
    ::setsockopt(fd_, SOL_SOCKET, SO_BROADCAST, &on, sizeof on);
  }
  ~UdpSocket() { ::close(fd_); }
  UdpSocket(const UdpSocket&) = delete;
  UdpSocket& operator=(const UdpSocket&) = delete;

  bool sendTo(const std::vector<std::uint8_t>& d, const char* ip, std::uint16_t port) {
    sockaddr_in a{};
    a.sin_family = AF_INET;
    a.sin_port = htons(port);
    ::inet_pton(AF_INET, ip, &a.sin_addr);
    return ::sendto(fd_, d.data(), d.size(), 0, reinterpret_cast<sockaddr*>(&a), sizeof a) ==
           static_cast<ssize_t>(d.size());
  }

  /// The next datagram within `timeout_ms`, with its source; empty if none came.
  std::vector<std::uint8_t> receive(int timeout_ms, std::string* from_ip = nullptr,
                                    std::uint16_t* from_port = nullptr) {
    pollfd p{fd_, POLLIN, 0};
    if (::poll(&p, 1, timeout_ms) <= 0) return {};
    std::vector<std::uint8_t> buf(4096);
    sockaddr_in a{};
    socklen_t len = sizeof a;
    const ssize_t n =
        ::recvfrom(fd_, buf.data(), buf.size(), 0, reinterpret_cast<sockaddr*>(&a), &len);
    if (n < 0) return {};
    buf.resize(static_cast<std::size_t>(n));
    if (from_ip != nullptr) {
      char text[INET_ADDRSTRLEN];
      ::inet_ntop(AF_INET, &a.sin_addr, text, sizeof text);
      *from_ip = text;
    }
    if (from_port != nullptr) *from_port = ntohs(a.sin_port);
    return buf;
  }

 private:
  int fd_ = -1;
};

}  // namespace petmoco::test
