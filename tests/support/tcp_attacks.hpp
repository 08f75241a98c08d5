// SPDX-License-Identifier: MIT
// Test and bench helper: misbehaving TCP clients against a loopback server (docs/safety.md,
// "Servers and clients under attack"), each an Attack for measureUnderAttack (stream_gaps.hpp):
// a line of megabytes without a newline, thousands of bad lines, long lines with the replies
// drained, many idle connections, a flood of junk. They run until `stop` is set.
#pragma once

#include <arpa/inet.h>
#include <netinet/in.h>
#include <poll.h>
#include <sys/socket.h>
#include <sys/time.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cerrno>
#include <chrono>
#include <cstdint>
#include <string>
#include <thread>
#include <vector>

namespace petmoco::test {

/// A connected loopback TCP socket, or -1.
inline int connectLoopback(std::uint16_t port) {
  const int fd = ::socket(AF_INET, SOCK_STREAM, 0);
  if (fd < 0) return -1;
  sockaddr_in a{};
  a.sin_family = AF_INET;
  a.sin_port = htons(port);
  a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  if (::connect(fd, reinterpret_cast<sockaddr*>(&a), sizeof a) != 0) {
    ::close(fd);
    return -1;
  }
  return fd;
}

/// Sends all of `data` (waiting while the peer does not read, so that `stop` is still seen) unless
/// `stop` is set; false if the peer went away.
inline bool sendAll(int fd, const char* data, std::size_t n, const std::atomic<bool>& stop) {
  while (n > 0 && !stop.load()) {
    const ssize_t k =
        ::send(fd, data, std::min<std::size_t>(n, 65536), MSG_NOSIGNAL | MSG_DONTWAIT);
    if (k < 0 && (errno == EAGAIN || errno == EWOULDBLOCK || errno == EINTR)) {
      pollfd p{fd, POLLOUT, 0};
      ::poll(&p, 1, 10);
      continue;
    }
    if (k <= 0) return false;
    data += k;
    n -= static_cast<std::size_t>(k);
  }
  return true;
}

inline bool sendAll(int fd, const std::uint8_t* data, std::size_t n,
                    const std::atomic<bool>& stop) {
  return sendAll(fd, reinterpret_cast<const char*>(data), n, stop);
}

inline void idleUntil(const std::atomic<bool>& stop) {
  while (!stop.load()) std::this_thread::sleep_for(std::chrono::milliseconds(5));
}

/// Ends the connection gracefully: our side's FIN, then what the server still sends is read and
/// dropped until it closes too (at most `timeout`). A plain close with unread data would reset
/// the connection, and the server would lose what it had not read yet.
inline void closeGracefully(int fd, std::chrono::seconds timeout) {
  ::shutdown(fd, SHUT_WR);
  timeval tv{};
  tv.tv_sec = static_cast<decltype(tv.tv_sec)>(timeout.count());
  ::setsockopt(fd, SOL_SOCKET, SO_RCVTIMEO, &tv, sizeof tv);
  const auto end = std::chrono::steady_clock::now() + timeout;
  char buf[65536];
  while (std::chrono::steady_clock::now() < end && ::recv(fd, buf, sizeof buf, 0) > 0) {
  }
  ::close(fd);
}

/// `mebibytes` MiB without a newline, then "\n" + `then` (a valid line after the junk), then
/// the connection is held until `stop`. With `complete`, all of it is sent even if `stop` comes
/// first and the connection is closed only once the server has read all of it and closed its
/// side (so that what the server made of the line after the junk can be checked).
inline void sendLongLine(std::uint16_t port, int mebibytes, const std::string& then,
                         const std::atomic<bool>& stop, bool complete = false) {
  const int fd = connectLoopback(port);
  if (fd < 0) return;
  const std::atomic<bool> never{false};
  const std::atomic<bool>& send_stop = complete ? never : stop;
  const std::string chunk(1 << 20, 'x');
  for (int k = 0; k < mebibytes && sendAll(fd, chunk.data(), chunk.size(), send_stop); ++k) {
  }
  const std::string next = "\n" + then;
  sendAll(fd, next.data(), next.size(), send_stop);
  idleUntil(stop);
  if (complete) {
    closeGracefully(fd, std::chrono::seconds(20));
  } else {
    ::close(fd);
  }
}

/// `count` lines of `line_bytes` that no parser accepts, in one go.
inline void sendBadLines(std::uint16_t port, int count, std::size_t line_bytes,
                         const std::atomic<bool>& stop) {
  const int fd = connectLoopback(port);
  if (fd < 0) return;
  std::string lines;
  for (int k = 0; k < count; ++k) {
    lines += "no_such_function(" + std::string(line_bytes, 'a') + std::to_string(k) + ")\n";
  }
  sendAll(fd, lines.data(), lines.size(), stop);
  idleUntil(stop);
  ::close(fd);
}

/// Lines of `line_bytes` one after the other while a second thread reads the replies (so that the
/// server can write them).
inline void sendLongLinesDrained(std::uint16_t port, std::size_t line_bytes,
                                 const std::atomic<bool>& stop) {
  const int fd = connectLoopback(port);
  if (fd < 0) return;
  std::thread drain([fd] {
    char buf[65536];
    while (::recv(fd, buf, sizeof buf, 0) > 0) {
    }
  });
  const std::string line = std::string(line_bytes, 'q') + "\n";
  while (!stop.load() && sendAll(fd, line.data(), line.size(), stop)) {
  }
  ::shutdown(fd, SHUT_RDWR);
  drain.join();
  ::close(fd);
}

/// `count` connections, alternately to each of `ports`, held open and idle until `stop`. Returns
/// how many of them the server had closed by then (end of stream seen).
inline int holdIdleConnections(const std::vector<std::uint16_t>& ports, int count,
                               const std::atomic<bool>& stop) {
  std::vector<int> fds;
  for (int k = 0; k < count && !stop.load(); ++k) {
    const int fd = connectLoopback(ports[static_cast<std::size_t>(k) % ports.size()]);
    if (fd >= 0) fds.push_back(fd);
  }
  idleUntil(stop);
  // The server takes a bounded number of connections from its listen queue per cycle: the last
  // ones may still be waiting there. Count until no more close for 200 ms (at most 2 s).
  std::vector<bool> closed(fds.size(), false);
  int closed_by_server = 0;
  const auto give_up = std::chrono::steady_clock::now() + std::chrono::seconds(2);
  auto last_change = std::chrono::steady_clock::now();
  while (std::chrono::steady_clock::now() < give_up &&
         std::chrono::steady_clock::now() - last_change < std::chrono::milliseconds(200)) {
    for (std::size_t i = 0; i < fds.size(); ++i) {
      if (closed[i]) continue;
      char buf[4096];
      ssize_t k = 0;
      while ((k = ::recv(fds[i], buf, sizeof buf, MSG_DONTWAIT)) > 0) {
      }
      if (k == 0) {
        closed[i] = true;
        ++closed_by_server;
        last_change = std::chrono::steady_clock::now();
      }
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  for (const int fd : fds) ::close(fd);
  return closed_by_server;
}

/// Pseudo-random junk (newlines included) as fast as the server takes it, for `duration`.
inline void flood(std::uint16_t port, std::chrono::milliseconds duration,
                  const std::atomic<bool>& stop) {
  const int fd = connectLoopback(port);
  if (fd < 0) return;
  std::string junk(1 << 16, '\0');
  for (std::size_t i = 0; i < junk.size(); ++i) {
    junk[i] = static_cast<char>((i * 2654435761u) >> 13);
  }
  const auto end = std::chrono::steady_clock::now() + duration;
  while (!stop.load() && std::chrono::steady_clock::now() < end &&
         sendAll(fd, junk.data(), junk.size(), stop)) {
  }
  ::close(fd);
}

}  // namespace petmoco::test
