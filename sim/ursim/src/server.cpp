// SPDX-License-Identifier: MIT
// UrSimServer: non-blocking listeners and clients, one packet a cycle, script lines, dashboard.
#include "petmoco/ursim/server.hpp"

#include <arpa/inet.h>
#include <fcntl.h>
#include <netinet/in.h>
#include <netinet/tcp.h>
#include <sys/socket.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <cstring>
#include <memory>
#include <vector>

#include "petmoco/error.hpp"

namespace petmoco::ursim {
namespace {

using Clock = std::chrono::steady_clock;

int listenOn(const std::string& address, std::uint16_t port, std::uint16_t& bound) {
  const int fd = ::socket(AF_INET, SOCK_STREAM | SOCK_NONBLOCK | SOCK_CLOEXEC, 0);
  if (fd < 0) throw NetworkError(std::string("ursim: socket: ") + std::strerror(errno));
  const int one = 1;
  ::setsockopt(fd, SOL_SOCKET, SO_REUSEADDR, &one, sizeof one);
  sockaddr_in a{};
  a.sin_family = AF_INET;
  a.sin_port = htons(port);
  if (::inet_pton(AF_INET, address.c_str(), &a.sin_addr) != 1) {
    ::close(fd);
    throw NetworkError("ursim: not an IPv4 address: '" + address + "'");
  }
  if (::bind(fd, reinterpret_cast<const sockaddr*>(&a), sizeof a) != 0 || ::listen(fd, 8) != 0) {
    const int e = errno;
    ::close(fd);
    throw NetworkError("ursim: cannot listen on " + address + ":" + std::to_string(port) + ": " +
                       std::strerror(e));
  }
  socklen_t len = sizeof a;
  ::getsockname(fd, reinterpret_cast<sockaddr*>(&a), &len);
  bound = ntohs(a.sin_port);
  return fd;
}

}  // namespace

struct UrSimServer::Client {
  int fd = -1;
  bool dashboard = false;
  std::string in;                 // partial input line
  std::vector<std::uint8_t> out;  // bytes not yet written
  Clock::time_point hold_until{};
  std::uint64_t sent = 0;          // packets handed to this client
  std::vector<std::uint8_t> pair;  // coalesce: the packet waiting for its partner
  bool closed = false;

  ~Client() {
    if (fd >= 0) ::close(fd);
  }
  void write(const std::uint8_t* p, std::size_t n) {
    out.insert(out.end(), p, p + n);
    flush();
  }
  void flush() {
    while (!out.empty() && !closed) {
      const ssize_t k = ::send(fd, out.data(), out.size(), MSG_NOSIGNAL | MSG_DONTWAIT);
      if (k > 0) {
        out.erase(out.begin(), out.begin() + k);
        continue;
      }
      if (k < 0 && errno == EINTR) continue;
      if (k < 0 && (errno == EAGAIN || errno == EWOULDBLOCK)) {
        if (out.size() > (1u << 20)) closed = true;  // a client that stopped reading
        return;
      }
      closed = true;
    }
  }
};

UrSimServer::UrSimServer(ServerConfig config)
    : config_(std::move(config)), controller_(config_.controller) {}

UrSimServer::~UrSimServer() { stop(); }

void UrSimServer::start() {
  if (running_) return;
  rt_listen_ = listenOn(config_.bind_address, config_.rt_port, rt_port_);
  try {
    dash_listen_ = listenOn(config_.bind_address, config_.dashboard_port, dashboard_port_);
  } catch (...) {
    ::close(rt_listen_);
    rt_listen_ = -1;
    throw;
  }
  running_ = true;
  thread_ = std::thread([this] { loop(); });
}

void UrSimServer::stop() noexcept {
  if (!running_.exchange(false)) return;
  if (thread_.joinable()) thread_.join();
  if (rt_listen_ >= 0) ::close(rt_listen_);
  if (dash_listen_ >= 0) ::close(dash_listen_);
  rt_listen_ = dash_listen_ = -1;
}

void UrSimServer::withController(const std::function<void(UrController&)>& fn) {
  std::lock_guard<std::mutex> lock(mutex_);
  fn(controller_);
}

void UrSimServer::loop() {
  std::vector<std::unique_ptr<Client>> clients;
  const auto period = std::chrono::duration_cast<Clock::duration>(
      std::chrono::duration<double>(config_.controller.period_s));
  const Faults& f = config_.faults;
  auto next = Clock::now();
  std::vector<std::uint8_t> packet(ur::kMaxRtPacketSize);
  const std::uint8_t garbage[7] = {0x3f, 0xe8, 0x00, 0x00, 0x12, 0x04, 0x14};
  while (running_) {
    next += period;
    std::this_thread::sleep_until(next);
    const auto now = Clock::now();
    if (now - next > 50 * period) next = now;  // we were suspended: do not burst

    // New clients.
    for (int lfd : {rt_listen_, dash_listen_}) {
      for (;;) {
        const int c = ::accept4(lfd, nullptr, nullptr, SOCK_NONBLOCK | SOCK_CLOEXEC);
        if (c < 0) break;
        const int one = 1;
        ::setsockopt(c, IPPROTO_TCP, TCP_NODELAY, &one, sizeof one);
        auto cl = std::make_unique<Client>();
        cl->fd = c;
        cl->dashboard = lfd == dash_listen_;
        if (cl->dashboard) {
          const char* hello = "Connected: Universal Robots Dashboard Server\n";
          cl->write(reinterpret_cast<const std::uint8_t*>(hello), std::strlen(hello));
        }
        clients.push_back(std::move(cl));
        ++clients_accepted_;
      }
    }

    std::lock_guard<std::mutex> lock(mutex_);
    // Input lines: scripts on the real-time port, commands on the dashboard.
    for (auto& cl : clients) {
      char buf[4096];
      for (;;) {
        const ssize_t k = ::recv(cl->fd, buf, sizeof buf, MSG_DONTWAIT);
        if (k > 0) {
          cl->in.append(buf, static_cast<std::size_t>(k));
          continue;
        }
        if (k == 0 || (errno != EAGAIN && errno != EWOULDBLOCK && errno != EINTR))
          cl->closed = true;
        break;
      }
      std::size_t pos;
      while ((pos = cl->in.find('\n')) != std::string::npos) {
        const std::string line = cl->in.substr(0, pos);
        cl->in.erase(0, pos + 1);
        if (cl->dashboard) {
          const std::string reply = controller_.dashboard(line) + "\n";
          cl->write(reinterpret_cast<const std::uint8_t*>(reply.data()), reply.size());
          if (line == "quit") cl->closed = true;
        } else {
          controller_.submitScript(line);
        }
      }
      if (cl->in.size() > 65536) cl->in.clear();  // no newline in 64 KiB: not URScript
    }

    for (CycleService* s : services_) s->beforeStep(controller_);
    controller_.step();
    for (CycleService* s : services_) s->afterStep(controller_);
    const std::size_t n = controller_.packet(packet.data(), packet.size());

    for (auto& cl : clients) {
      if (cl->dashboard || cl->closed) continue;
      const std::uint64_t k = ++cl->sent;
      if (f.drop_every != 0 && k % f.drop_every == 0) continue;
      if (f.late_every != 0 && k % f.late_every == 0) {
        cl->hold_until = now + std::chrono::duration_cast<Clock::duration>(
                                   std::chrono::duration<double>(f.late_s));
      }
      if (f.garbage_every != 0 && k % f.garbage_every == 0) {
        cl->out.insert(cl->out.end(), garbage, garbage + sizeof garbage);
      }
      if (f.coalesce && cl->pair.empty()) {
        cl->pair.assign(packet.begin(), packet.begin() + static_cast<long>(n));
        continue;
      }
      if (!cl->pair.empty()) {
        cl->out.insert(cl->out.end(), cl->pair.begin(), cl->pair.end());
        cl->pair.clear();
      }
      const bool hold = Clock::now() < cl->hold_until;
      if (f.split && !hold) {
        cl->out.insert(cl->out.end(), packet.begin(), packet.begin() + 1);
        cl->flush();
        std::this_thread::sleep_for(std::chrono::microseconds(300));
        cl->out.insert(cl->out.end(), packet.begin() + 1,
                       packet.begin() + static_cast<long>(n / 2));
        cl->flush();
        std::this_thread::sleep_for(std::chrono::microseconds(300));
        cl->out.insert(cl->out.end(), packet.begin() + static_cast<long>(n / 2),
                       packet.begin() + static_cast<long>(n));
      } else {
        cl->out.insert(cl->out.end(), packet.begin(), packet.begin() + static_cast<long>(n));
      }
      if (!hold) cl->flush();
      ++packets_sent_;
      if (f.disconnect_after != 0 && k >= f.disconnect_after) {
        cl->flush();
        cl->closed = true;
      }
    }
    for (auto& cl : clients) {
      if (cl->dashboard && !cl->closed) cl->flush();
      if (!cl->dashboard && !cl->closed && Clock::now() >= cl->hold_until) cl->flush();
    }
    for (std::size_t i = 0; i < clients.size();) {
      if (clients[i]->closed) {
        clients.erase(clients.begin() + static_cast<long>(i));
      } else {
        ++i;
      }
    }
  }
}

}  // namespace petmoco::ursim
