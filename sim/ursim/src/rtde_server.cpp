// SPDX-License-Identifier: MIT
// RtdeServer: non-blocking RTDE listener and clients, driven by the simulator's cycle.
#include "petmoco/ursim/rtde_server.hpp"

#include <arpa/inet.h>
#include <netinet/in.h>
#include <netinet/tcp.h>
#include <sys/socket.h>
#include <unistd.h>

#include <algorithm>
#include <cerrno>
#include <cmath>
#include <cstring>
#include <ctime>
#include <limits>

#include "petmoco/error.hpp"

namespace petmoco::ursim {
namespace {

std::int64_t threadCpuNs() noexcept {
  timespec ts{};
  ::clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return static_cast<std::int64_t>(ts.tv_sec) * 1'000'000'000 + ts.tv_nsec;
}

}  // namespace

struct RtdeServer::Client {
  int fd = -1;
  std::unique_ptr<RtdeSession> session;
  bool closed = false;
  ~Client() {
    if (fd >= 0) ::close(fd);
  }
  void flush(std::size_t max_output) {
    std::vector<std::uint8_t>& out = session->output();
    std::size_t sent = 0;
    while (sent < out.size() && !closed) {
      const ssize_t k =
          ::send(fd, out.data() + sent, out.size() - sent, MSG_NOSIGNAL | MSG_DONTWAIT);
      if (k > 0) {
        sent += static_cast<std::size_t>(k);
        continue;
      }
      if (k < 0 && errno == EINTR) continue;
      if (k < 0 && (errno == EAGAIN || errno == EWOULDBLOCK)) break;
      closed = true;
    }
    out.erase(out.begin(), out.begin() + static_cast<long>(sent));
    if (out.size() > max_output) closed = true;
  }
};

RtdeServer::RtdeServer(RtdeServerConfig config) : config_(std::move(config)) {}

RtdeServer::~RtdeServer() {
  clients_.clear();
  if (listen_fd_ >= 0) ::close(listen_fd_);
}

void RtdeServer::listen() {
  const int fd = ::socket(AF_INET, SOCK_STREAM | SOCK_NONBLOCK | SOCK_CLOEXEC, 0);
  if (fd < 0) throw NetworkError(std::string("ursim: socket: ") + std::strerror(errno));
  const int one = 1;
  ::setsockopt(fd, SOL_SOCKET, SO_REUSEADDR, &one, sizeof one);
  sockaddr_in a{};
  a.sin_family = AF_INET;
  a.sin_port = htons(config_.port);
  if (::inet_pton(AF_INET, config_.bind_address.c_str(), &a.sin_addr) != 1) {
    ::close(fd);
    throw NetworkError("ursim: not an IPv4 address: '" + config_.bind_address + "'");
  }
  if (::bind(fd, reinterpret_cast<const sockaddr*>(&a), sizeof a) != 0 ||
      ::listen(fd, SOMAXCONN) != 0) {
    const int e = errno;
    ::close(fd);
    throw NetworkError("ursim: cannot listen on " + config_.bind_address + ":" +
                       std::to_string(config_.port) + " (RTDE): " + std::strerror(e));
  }
  socklen_t len = sizeof a;
  ::getsockname(fd, reinterpret_cast<sockaddr*>(&a), &len);
  port_ = ntohs(a.sin_port);
  listen_fd_ = fd;
}

std::int64_t RtdeServer::cycleWorkQuantileNs(double q) const noexcept {
  const std::uint64_t n = cyclesMeasured();
  if (n == 0) return 0;
  const double clamped = q < 0.0 ? 0.0 : (q > 1.0 ? 1.0 : q);
  const auto rank = static_cast<std::uint64_t>(std::ceil(clamped * static_cast<double>(n)));
  std::uint64_t seen = 0;
  for (std::size_t i = 0; i < kWorkBins; ++i) {
    seen += work_[i].load(std::memory_order_relaxed);
    if (seen >= rank && seen > 0) return static_cast<std::int64_t>(i + 1) * kWorkBinNs;
  }
  return static_cast<std::int64_t>(kWorkBins) * kWorkBinNs;
}

std::uint64_t RtdeServer::cyclesMeasured() const noexcept {
  std::uint64_t n = 0;
  for (const auto& b : work_) n += b.load(std::memory_order_relaxed);
  return n;
}

void RtdeServer::resetWorkStats() noexcept {
  for (auto& b : work_) b.store(0, std::memory_order_relaxed);
}

void RtdeServer::beforeStep(UrController& controller) {
  if (listen_fd_ < 0) return;
  const std::int64_t cpu0 = threadCpuNs();
  struct Add {
    std::int64_t& total;
    std::int64_t t0;
    ~Add() { total = threadCpuNs() - t0; }
  } add{cycle_cpu_ns_, cpu0};
  for (int i = 0; i < 64; ++i) {
    const int c = ::accept4(listen_fd_, nullptr, nullptr, SOCK_NONBLOCK | SOCK_CLOEXEC);
    if (c < 0) break;
    if (clients_.size() >= config_.max_clients) {
      ::close(c);
      ++refused_;
      continue;
    }
    const int one = 1;
    ::setsockopt(c, IPPROTO_TCP, TCP_NODELAY, &one, sizeof one);
    auto cl = std::make_unique<Client>();
    cl->fd = c;
    cl->session = std::make_unique<RtdeSession>(controller, &ownership_);
    clients_.push_back(std::move(cl));
    ++accepted_;
  }
  const double now = std::numeric_limits<double>::quiet_NaN();
  for (auto& cl : clients_) {
    // Bounded work per client and cycle: what it sent beyond that waits (first in the session,
    // then in the kernel), so that no client can take the cycle from the others.
    std::size_t spent = cl->session->process(config_.max_work_per_cycle, now);
    std::uint8_t buf[8192];
    for (int reads = 0; reads < 8 && !cl->closed && spent < config_.max_work_per_cycle; ++reads) {
      const std::size_t room = std::min(sizeof buf, cl->session->room());
      if (room == 0) break;
      const ssize_t k = ::recv(cl->fd, buf, room, MSG_DONTWAIT);
      if (k > 0) {
        cl->session->feed(buf, static_cast<std::size_t>(k));
        spent += cl->session->process(config_.max_work_per_cycle - spent, now);
        if (cl->session->broken()) cl->closed = true;
        continue;
      }
      if (k == 0 || (errno != EAGAIN && errno != EWOULDBLOCK && errno != EINTR)) cl->closed = true;
      break;
    }
    if (cl->session->broken()) cl->closed = true;
    cl->flush(config_.max_output);
  }
}

void RtdeServer::afterStep(UrController& /*controller*/) {
  if (listen_fd_ < 0) return;
  const std::int64_t cpu0 = threadCpuNs();
  for (auto& cl : clients_) {
    if (cl->closed) continue;
    const std::uint64_t before = cl->session->stats().data_packages_out;
    cl->session->onCycle();
    packages_ += cl->session->stats().data_packages_out - before;
    cl->flush(config_.max_output);
  }
  for (std::size_t i = 0; i < clients_.size();) {
    if (clients_[i]->closed) {
      clients_.erase(clients_.begin() + static_cast<long>(i));
    } else {
      ++i;
    }
  }
  const std::int64_t work = cycle_cpu_ns_ + (threadCpuNs() - cpu0);
  cycle_cpu_ns_ = 0;
  const auto bin = static_cast<std::size_t>(
      std::min<std::int64_t>(work / kWorkBinNs, static_cast<std::int64_t>(kWorkBins) - 1));
  work_[bin].fetch_add(1, std::memory_order_relaxed);
}

}  // namespace petmoco::ursim
