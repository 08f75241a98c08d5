// SPDX-License-Identifier: MIT
// UDP transport (POSIX sockets, Linux ppoll for sub-millisecond timeouts).
#include "petmoco/net/udp_transport.hpp"

#include <arpa/inet.h>
#include <fcntl.h>
#include <netinet/in.h>
#include <poll.h>
#include <sys/socket.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>

#include "petmoco/error.hpp"

namespace petmoco::net {

namespace {

sockaddr_in toSockaddr(const Endpoint& e) noexcept {
  sockaddr_in a{};
  a.sin_family = AF_INET;
  a.sin_addr.s_addr = htonl(e.ip);
  a.sin_port = htons(e.port);
  return a;
}

std::string errnoText(const char* what) { return std::string(what) + ": " + std::strerror(errno); }

}  // namespace

bool parseIpv4(const std::string& text, std::uint32_t& ip) noexcept {
  in_addr a{};
  if (inet_pton(AF_INET, text.c_str(), &a) != 1) return false;
  ip = ntohl(a.s_addr);
  return true;
}

std::string formatIpv4(std::uint32_t ip) {
  return std::to_string(ip >> 24) + "." + std::to_string((ip >> 16) & 0xFF) + "." +
         std::to_string((ip >> 8) & 0xFF) + "." + std::to_string(ip & 0xFF);
}

UdpTransport::UdpTransport(const UdpConfig& config) {
  if (!parseIpv4(config.server_ip, server_.ip)) {
    throw ConfigError("UdpTransport: server_ip '" + config.server_ip + "' is not an IPv4 address");
  }
  server_.port = config.server_port;
  if (config.broadcast_ip.empty()) {
    broadcast_.ip = proto::dvrkBroadcastAddress(server_.ip);
  } else if (!parseIpv4(config.broadcast_ip, broadcast_.ip)) {
    throw ConfigError("UdpTransport: broadcast_ip '" + config.broadcast_ip +
                      "' is not an IPv4 address");
  }
  broadcast_.port = config.server_port;
  Endpoint local;
  if (!parseIpv4(config.local_ip, local.ip)) {
    throw ConfigError("UdpTransport: local_ip '" + config.local_ip + "' is not an IPv4 address");
  }
  local.port = config.local_port;

  fd_ = ::socket(AF_INET, SOCK_DGRAM | SOCK_NONBLOCK | SOCK_CLOEXEC, 0);
  if (fd_ < 0) throw NetworkError(errnoText("UdpTransport: socket"));
  const int on = 1;
  if (::setsockopt(fd_, SOL_SOCKET, SO_BROADCAST, &on, sizeof(on)) != 0) {
    const std::string msg = errnoText("UdpTransport: SO_BROADCAST");
    ::close(fd_);
    throw NetworkError(msg);
  }
  const sockaddr_in la = toSockaddr(local);
  if (::bind(fd_, reinterpret_cast<const sockaddr*>(&la), sizeof(la)) != 0) {
    const std::string msg = errnoText(
        ("UdpTransport: bind " + config.local_ip + ":" + std::to_string(local.port)).c_str());
    ::close(fd_);
    throw NetworkError(msg);
  }
  sockaddr_in bound{};
  socklen_t len = sizeof(bound);
  ::getsockname(fd_, reinterpret_cast<sockaddr*>(&bound), &len);
  local_.ip = ntohl(bound.sin_addr.s_addr);
  local_.port = ntohs(bound.sin_port);
}

UdpTransport::~UdpTransport() {
  if (fd_ >= 0) ::close(fd_);
}

bool UdpTransport::send(const std::uint8_t* data, std::size_t size, Destination dest) noexcept {
  const sockaddr_in to = toSockaddr(dest == Destination::kBroadcast ? broadcast_ : server_);
  for (;;) {
    const ssize_t n =
        ::sendto(fd_, data, size, 0, reinterpret_cast<const sockaddr*>(&to), sizeof(to));
    if (n == static_cast<ssize_t>(size)) return true;
    if (n < 0 && errno == EINTR) continue;
    ++send_errors_;
    return false;
  }
}

RecvResult UdpTransport::receive(std::uint8_t* buffer, std::size_t capacity,
                                 std::chrono::nanoseconds timeout) noexcept {
  RecvResult r;
  const Clock::time_point deadline = Clock::now() + timeout;
  for (;;) {
    sockaddr_in from{};
    socklen_t len = sizeof(from);
    const ssize_t n =
        ::recvfrom(fd_, buffer, capacity, MSG_TRUNC, reinterpret_cast<sockaddr*>(&from), &len);
    if (n >= 0) {
      r.status = RecvStatus::kOk;
      r.size = static_cast<std::size_t>(n);
      r.truncated = r.size > capacity;
      r.from.ip = ntohl(from.sin_addr.s_addr);
      r.from.port = ntohs(from.sin_port);
      return r;
    }
    if (errno == EINTR) continue;
    if (errno != EAGAIN && errno != EWOULDBLOCK) {
      // ICMP port unreachable from an earlier send shows up here as ECONNREFUSED: not fatal.
      if (errno == ECONNREFUSED) continue;
      ++receive_errors_;
      r.status = RecvStatus::kError;
      return r;
    }
    const auto remaining = deadline - Clock::now();
    if (remaining <= Clock::duration::zero()) {
      r.status = RecvStatus::kTimeout;
      return r;
    }
    const auto ns = std::chrono::duration_cast<std::chrono::nanoseconds>(remaining).count();
    timespec ts{};
    ts.tv_sec = static_cast<time_t>(ns / 1000000000);
    ts.tv_nsec = static_cast<long>(ns % 1000000000);
    pollfd pfd{fd_, POLLIN, 0};
    const int p = ::ppoll(&pfd, 1, &ts, nullptr);
    if (p < 0 && errno != EINTR) {
      ++receive_errors_;
      r.status = RecvStatus::kError;
      return r;
    }
  }
}

}  // namespace petmoco::net
