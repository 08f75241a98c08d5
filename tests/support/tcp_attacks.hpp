// SPDX-License-Identifier: MIT
// Test and bench helper: misbehaving TCP clients against a loopback server (docs/safety.md,
// "Servers and clients under attack"), each an Attack for measureUnderAttack (stream_gaps.hpp):
// a line of megabytes without a newline, thousands of bad lines, long lines with the replies
// drained, many idle connections, a flood of junk. They run until `stop` is set.
#pragma once

#include <arpa/inet.h>
#include <netinet/in.h>
#include <sys/socket.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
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

/// Sends all of `data` (blocking) unless `stop` is set; false if the peer went away.
inline bool sendAll(int fd, const char* data, std::size_t n, const std::atomic<bool>& stop) {
  while (n > 0 && !stop.load()) {
    const ssize_t k = ::send(fd, data, std::min<std::size_t>(n, 65536), MSG_NOSIGNAL);
    if (k <= 0) return false;
    data += k;
    n -= static_cast<std::size_t>(k);
  }
  return true;
}

inline void idleUntil(const std::atomic<bool>& stop) {
  while (!stop.load()) std::this_thread::sleep_for(std::chrono::milliseconds(5));
}

/// `mebibytes` MiB without a newline, then "\n" + `then` (a valid line after the junk).
inline void sendLongLine(std::uint16_t port, int mebibytes, const std::string& then,
                         const std::atomic<bool>& stop) {
  const int fd = connectLoopback(port);
  if (fd < 0) return;
  const std::string chunk(1 << 20, 'x');
  for (int k = 0; k < mebibytes && sendAll(fd, chunk.data(), chunk.size(), stop); ++k) {
  }
  const std::string next = "\n" + then;
  sendAll(fd, next.data(), next.size(), stop);
  idleUntil(stop);
  ::close(fd);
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
  int closed_by_server = 0;
  for (const int fd : fds) {
    char buf[4096];
    ssize_t k = 0;
    while ((k = ::recv(fd, buf, sizeof buf, MSG_DONTWAIT)) > 0) {
    }
    if (k == 0) ++closed_by_server;
    ::close(fd);
  }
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
