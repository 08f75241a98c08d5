// SPDX-License-Identifier: MIT
// TcpStream: POSIX TCP socket, ppoll-paced reads, non-blocking writes with a fixed queue.
#include "petmoco/ur/tcp_stream.hpp"

#include <arpa/inet.h>
#include <netdb.h>
#include <netinet/in.h>
#include <netinet/tcp.h>
#include <poll.h>
#include <sys/socket.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cstring>

#include "petmoco/error.hpp"

namespace petmoco::ur {

TcpStream::~TcpStream() { close(); }

void TcpStream::close() noexcept {
  if (fd_ >= 0) ::close(fd_);
  fd_ = -1;
  pending_len_ = 0;
}

void TcpStream::connect(const std::string& host, std::uint16_t port,
                        std::chrono::milliseconds timeout) {
  close();
  addrinfo hints{};
  hints.ai_family = AF_INET;
  hints.ai_socktype = SOCK_STREAM;
  addrinfo* res = nullptr;
  const std::string service = std::to_string(port);
  const int gai = ::getaddrinfo(host.c_str(), service.c_str(), &hints, &res);
  if (gai != 0 || res == nullptr) {
    throw NetworkError("ur: cannot resolve '" + host + "': " + ::gai_strerror(gai));
  }
  sockaddr_in addr{};
  std::memcpy(&addr, res->ai_addr, sizeof addr);
  ::freeaddrinfo(res);

  const int fd = ::socket(AF_INET, SOCK_STREAM | SOCK_NONBLOCK | SOCK_CLOEXEC, 0);
  if (fd < 0) throw NetworkError(std::string("ur: socket: ") + std::strerror(errno));
  const int one = 1;
  ::setsockopt(fd, IPPROTO_TCP, TCP_NODELAY, &one, sizeof one);
  const std::string where = host + ":" + service;
  if (::connect(fd, reinterpret_cast<const sockaddr*>(&addr), sizeof addr) != 0) {
    if (errno != EINPROGRESS) {
      const int e = errno;
      ::close(fd);
      throw NetworkError("ur: connect " + where + ": " + std::strerror(e));
    }
    pollfd pfd{fd, POLLOUT, 0};
    const int r = ::poll(&pfd, 1, static_cast<int>(timeout.count()));
    if (r == 0) {
      ::close(fd);
      throw TimeoutError("ur: connect " + where + ": no answer within " +
                         std::to_string(timeout.count()) + " ms");
    }
    int err = 0;
    socklen_t len = sizeof err;
    ::getsockopt(fd, SOL_SOCKET, SO_ERROR, &err, &len);
    if (r < 0 || err != 0) {
      ::close(fd);
      throw NetworkError("ur: connect " + where + ": " + std::strerror(r < 0 ? errno : err));
    }
  }
  fd_ = fd;
}

bool TcpStream::flush() noexcept {
  while (pending_len_ > 0 && fd_ >= 0) {
    const ssize_t n = ::send(fd_, pending_.data(), pending_len_, MSG_NOSIGNAL | MSG_DONTWAIT);
    if (n > 0) {
      const auto k = static_cast<std::size_t>(n);
      std::memmove(pending_.data(), pending_.data() + k, pending_len_ - k);
      pending_len_ -= k;
      continue;
    }
    if (n < 0 && errno == EINTR) continue;
    if (n < 0 && (errno == EAGAIN || errno == EWOULDBLOCK)) return false;
    close();
    return false;
  }
  return pending_len_ == 0;
}

bool TcpStream::write(const std::uint8_t* data, std::size_t n) noexcept {
  if (fd_ < 0) return false;
  flush();
  if (fd_ < 0 || pending_len_ + n > pending_.size()) return false;
  std::memcpy(pending_.data() + pending_len_, data, n);
  pending_len_ += n;
  flush();
  return fd_ >= 0;
}

long TcpStream::read(std::uint8_t* buf, std::size_t capacity,
                     std::chrono::microseconds timeout) noexcept {
  if (fd_ < 0) return -1;
  flush();
  const auto deadline = std::chrono::steady_clock::now() + timeout;
  for (;;) {
    const ssize_t n = ::recv(fd_, buf, capacity, MSG_DONTWAIT);
    if (n > 0) return static_cast<long>(n);
    if (n == 0) {
      close();
      return -1;
    }
    if (errno == EINTR) continue;
    if (errno != EAGAIN && errno != EWOULDBLOCK) {
      close();
      return -1;
    }
    const auto now = std::chrono::steady_clock::now();
    if (now >= deadline) return 0;
    const auto left = std::chrono::duration_cast<std::chrono::nanoseconds>(deadline - now);
    timespec ts{static_cast<time_t>(left.count() / 1000000000),
                static_cast<long>(left.count() % 1000000000)};
    pollfd pfd{fd_, POLLIN, 0};
    const int r = ::ppoll(&pfd, 1, &ts, nullptr);
    if (r < 0 && errno != EINTR) {
      close();
      return -1;
    }
  }
}

void sendProgram(const std::string& host, std::uint16_t port, std::string_view program,
                 std::chrono::milliseconds timeout) {
  TcpStream s;
  s.connect(host, port, timeout);
  const auto deadline = std::chrono::steady_clock::now() + timeout;
  std::size_t sent = 0;
  while (sent < program.size()) {
    const std::size_t chunk = std::min<std::size_t>(program.size() - sent, 4096);
    if (s.write(reinterpret_cast<const std::uint8_t*>(program.data() + sent), chunk)) {
      sent += chunk;
      continue;
    }
    if (!s.isOpen()) throw NetworkError("ur: the script port closed while sending the program");
    if (std::chrono::steady_clock::now() > deadline) {
      throw NetworkError("ur: the program could not be sent within " +
                         std::to_string(timeout.count()) + " ms");
    }
    std::uint8_t scratch[256];
    s.read(scratch, sizeof scratch, std::chrono::microseconds(1000));  // let the queue drain
  }
  // Wait until the queue is empty, discarding what the port streams back (30001/30002/30003 send
  // state packets).
  while (s.pending() > 0 && s.isOpen()) {
    if (std::chrono::steady_clock::now() > deadline) {
      throw NetworkError("ur: the program could not be sent within " +
                         std::to_string(timeout.count()) + " ms");
    }
    std::uint8_t scratch[2048];
    s.read(scratch, sizeof scratch, std::chrono::microseconds(1000));
  }
}

}  // namespace petmoco::ur
