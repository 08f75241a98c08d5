// SPDX-License-Identifier: MIT
// RtClient: POSIX TCP socket, ppoll-paced reads into the framer, non-blocking command writes.
#include "petmoco/ur/rt_client.hpp"

#include <arpa/inet.h>
#include <fcntl.h>
#include <netdb.h>
#include <netinet/in.h>
#include <netinet/tcp.h>
#include <poll.h>
#include <sys/socket.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <string>
#include <utility>

#include "petmoco/error.hpp"

namespace petmoco::ur {

RtClient::RtClient(RtClientConfig config)
    : config_(std::move(config)), stream_(config_.expected_version, config_.period_s) {}

RtClient::~RtClient() { close(); }

void RtClient::close() noexcept {
  if (fd_ >= 0) ::close(fd_);
  fd_ = -1;
  pending_len_ = 0;
}

void RtClient::connect() {
  close();
  addrinfo hints{};
  hints.ai_family = AF_INET;
  hints.ai_socktype = SOCK_STREAM;
  addrinfo* res = nullptr;
  const std::string port = std::to_string(config_.port);
  const int gai = ::getaddrinfo(config_.host.c_str(), port.c_str(), &hints, &res);
  if (gai != 0 || res == nullptr) {
    throw NetworkError("ur: cannot resolve '" + config_.host + "': " + ::gai_strerror(gai));
  }
  sockaddr_in addr{};
  std::memcpy(&addr, res->ai_addr, sizeof addr);
  ::freeaddrinfo(res);

  const int fd = ::socket(AF_INET, SOCK_STREAM | SOCK_NONBLOCK | SOCK_CLOEXEC, 0);
  if (fd < 0) throw NetworkError(std::string("ur: socket: ") + std::strerror(errno));
  const int one = 1;
  ::setsockopt(fd, IPPROTO_TCP, TCP_NODELAY, &one, sizeof one);
  const std::string where = config_.host + ":" + port;
  if (::connect(fd, reinterpret_cast<const sockaddr*>(&addr), sizeof addr) != 0) {
    if (errno != EINPROGRESS) {
      const int e = errno;
      ::close(fd);
      throw NetworkError("ur: connect " + where + ": " + std::strerror(e));
    }
    pollfd pfd{fd, POLLOUT, 0};
    const int r = ::poll(&pfd, 1, static_cast<int>(config_.connect_timeout.count()));
    if (r == 0) {
      ::close(fd);
      throw TimeoutError("ur: connect " + where + ": no answer within " +
                         std::to_string(config_.connect_timeout.count()) + " ms");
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
  stream_.reset();
}

void RtClient::reconnect() { connect(); }

void RtClient::lost() noexcept {
  close();
  ++stats_.disconnects;
}

bool RtClient::waitForState(std::chrono::microseconds timeout) noexcept {
  if (fd_ < 0) return false;
  flush();
  const auto deadline = std::chrono::steady_clock::now() + timeout;
  std::size_t decoded = 0;
  for (;;) {
    // Read everything available now.
    for (;;) {
      RtFramer& f = stream_.framer();
      const std::size_t room = f.writable();
      const ssize_t n = ::recv(fd_, f.writePtr(), room, MSG_DONTWAIT);
      if (n > 0) {
        f.commit(static_cast<std::size_t>(n));
        stats_.bytes_received += static_cast<std::uint64_t>(n);
        decoded += stream_.drain(stats_);
        // A peer that never stops sending (junk or a flood) must not hold us past the deadline.
        if (std::chrono::steady_clock::now() >= deadline) return decoded > 0;
        continue;
      }
      if (n == 0) {
        lost();
        return decoded > 0;
      }
      if (errno == EINTR) continue;
      if (errno != EAGAIN && errno != EWOULDBLOCK) {
        lost();
        return decoded > 0;
      }
      break;
    }
    if (decoded > 0) return true;
    const auto now = std::chrono::steady_clock::now();
    if (now >= deadline) return false;
    const auto left = std::chrono::duration_cast<std::chrono::nanoseconds>(deadline - now);
    timespec ts{static_cast<time_t>(left.count() / 1000000000),
                static_cast<long>(left.count() % 1000000000)};
    pollfd pfd{fd_, POLLIN, 0};
    const int r = ::ppoll(&pfd, 1, &ts, nullptr);
    if (r < 0 && errno != EINTR) {
      lost();
      return false;
    }
  }
}

bool RtClient::flush() noexcept {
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
    lost();
    return false;
  }
  return pending_len_ == 0;
}

bool RtClient::sendRaw(const char* line, std::size_t length) noexcept {
  if (fd_ < 0 || length == 0) {
    ++stats_.send_failures;
    return false;
  }
  flush();
  if (pending_len_ + length > pending_.size()) {
    ++stats_.send_failures;
    return false;
  }
  std::memcpy(pending_.data() + pending_len_, line, length);
  pending_len_ += length;
  flush();
  if (fd_ < 0) {
    ++stats_.send_failures;
    return false;
  }
  ++stats_.commands_sent;
  return true;
}

bool RtClient::send(const Command& command) noexcept {
  const FormatResult r =
      formatCommand(command, config_.limits, config_.format, line_.data(), line_.size());
  if (r.clamped) ++stats_.commands_clamped;
  if (r.replaced_by_stop) ++stats_.commands_replaced_by_stop;
  if (r.length == 0) {
    ++stats_.send_failures;
    return false;
  }
  return sendRaw(line_.data(), r.length);
}

}  // namespace petmoco::ur
